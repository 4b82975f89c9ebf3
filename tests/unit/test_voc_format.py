"""VOC + relations: round trip, LabelImg 1.8.6 compatibility, preservation of foreign content."""

from lxml import etree

from labelimg_rel.formats.voc import parse_voc, read_voc, to_voc_bytes, write_voc
from labelimg_rel.model import RobotPosition

PLAIN_LABELIMG = b"""<annotation>
  <folder>imgs</folder><filename>a.jpg</filename><path>/x/a.jpg</path>
  <source><database>Unknown</database></source>
  <size><width>640</width><height>480</height><depth>3</depth></size>
  <segmented>0</segmented>
  <object><name>cup</name><pose>Unspecified</pose><truncated>0</truncated><difficult>1</difficult>
    <bndbox><xmin>10</xmin><ymin>20</ymin><xmax>30</xmax><ymax>40</ymax></bndbox></object>
  <object><name>plate</name><pose>Unspecified</pose><truncated>0</truncated><difficult>0</difficult>
    <bndbox><xmin>50</xmin><ymin>60</ymin><xmax>70</xmax><ymax>80</ymax></bndbox></object>
</annotation>"""


def test_round_trip_keeps_boxes_relations_ids_and_robot_position(tmp_path, two_cups):
    two_cups.verified = True
    two_cups.relations[1].flag = "ambiguous: 2 boxes labelled 'cup'"
    two_cups.robot_position = RobotPosition(0.5, -0.1, 0.33, "base_link", 1650000000003000000, 3.0)
    path = tmp_path / "a.xml"
    write_voc(two_cups, path)
    back = read_voc(path)
    assert back.boxes == two_cups.boxes
    assert back.relations == two_cups.relations
    assert back.robot_position == two_cups.robot_position
    assert back.verified is True
    assert to_voc_bytes(back) == path.read_bytes()


def test_plain_labelimg_file_gets_ids_in_document_order():
    ann = parse_voc(PLAIN_LABELIMG)
    assert [(b.id, b.label) for b in ann.boxes.values()] == [(1, "cup"), (2, "plate")]
    assert ann.boxes[1].difficult and not ann.verified and ann.relations == {}


def test_labelimg_reader_sees_our_boxes(tmp_path, two_cups):
    """Parse our output exactly as LabelImg 1.8.6's PascalVocReader does."""
    two_cups.verified = True
    write_voc(two_cups, tmp_path / "a.xml")
    root = etree.parse(str(tmp_path / "a.xml"), etree.XMLParser(encoding="utf-8")).getroot()
    assert root.attrib["verified"] == "yes"
    shapes = []
    for obj in root.iter("object"):
        bnd = obj.find("bndbox")
        label = obj.find("name").text
        xmin = int(float(bnd.find("xmin").text))
        ymax = int(float(bnd.find("ymax").text))
        flag = obj.find("difficult")
        difficult = bool(int(flag.text)) if flag is not None else False
        shapes.append((label, xmin, ymax, difficult))
    assert shapes == [("cup", 10, 100, False), ("cup", 300, 100, False),
                      ("robot manipulator", 150, 400, False)]


def test_unknown_elements_survive_a_resave():
    data = PLAIN_LABELIMG.replace(
        b"<segmented>0</segmented>",
        b"<segmented>0</segmented><weather kind='rain'>wet</weather>").replace(
        b"<truncated>0</truncated><difficult>1</difficult>",
        b"<truncated>0</truncated><difficult>1</difficult><occluded>1</occluded>")
    ann = parse_voc(data)
    out = to_voc_bytes(ann)
    again = etree.fromstring(out)
    assert again.find("weather").get("kind") == "rain"
    assert again.find("object/occluded").text == "1"
    assert parse_voc(out).boxes == ann.boxes


def test_unknown_labels_and_predicates_are_kept(two_cups):
    two_cups.add_box("spoon", (5, 5, 9, 9))
    two_cups.add_relation(4, "inside", 1)
    back = parse_voc(to_voc_bytes(two_cups))
    assert back.boxes[4].label == "spoon" and back.relations[3].predicate == "inside"


def test_scripts_walking_every_object_element_see_only_boxes(two_cups):
    """darknet's voc_label.py and the like walk root.iter('object'): relations must not confuse
    them."""
    root = etree.fromstring(to_voc_bytes(two_cups))
    assert [o.find("name").text for o in root.iter("object")] == ["cup", "cup", "robot manipulator"]


def test_relations_in_the_first_design_spelling_load():
    data = PLAIN_LABELIMG.replace(b"</annotation>", b"<relation><id>5</id><subject>2</subject>"
                                  b"<predicate>above</predicate><object>1</object></relation>"
                                  b"</annotation>")
    assert parse_voc(data).relations[5].key == (2, "above", 1)
