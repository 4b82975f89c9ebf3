"""The selection model (labelimg_rel/selection.py): what the canvas and the panels share about
which boxes and relations are selected, tested without a window."""

from labelimg_rel.selection import Selection


def observed(selection: Selection) -> list[tuple[list[int], list[int]]]:
    seen: list[tuple[list[int], list[int]]] = []
    selection.observe(lambda: seen.append((selection.boxes, selection.relations)))
    return seen


def test_a_new_selection_is_empty():
    selection = Selection()
    assert selection.boxes == [] and selection.relations == [] and not selection


def test_setting_a_selection_tells_observers_what_is_selected_now():
    selection = Selection()
    seen = observed(selection)
    assert selection.set([3, 1], [7]) is True
    assert seen == [([3, 1], [7])]
    assert bool(selection)


def test_setting_the_same_selection_again_tells_nobody():
    selection = Selection()
    selection.set([2], [5])
    seen = observed(selection)
    assert selection.set([2], [5]) is False
    assert seen == []


def test_an_id_given_twice_is_selected_once_in_its_first_place():
    selection = Selection()
    selection.set([4, 2, 4, 9, 2])
    assert selection.boxes == [4, 2, 9]


def test_clear_drops_boxes_and_relations():
    selection = Selection()
    selection.set([1], [2])
    seen = observed(selection)
    assert selection.clear() is True
    assert seen == [([], [])]
    assert selection.clear() is False


def test_a_deleted_box_leaves_the_selection_and_the_rest_stays():
    selection = Selection()
    selection.set([1, 2, 3], [10, 11])
    assert selection.forget(boxes=[2], relations=[11]) is True
    assert (selection.boxes, selection.relations) == ([1, 3], [10])
    assert selection.forget(boxes=[99]) is False


def test_the_lists_handed_out_are_copies():
    selection = Selection()
    selection.set([1], [2])
    selection.boxes.append(5)
    selection.relations.clear()
    assert (selection.boxes, selection.relations) == ([1], [2])


def test_an_observer_that_changes_the_selection_leaves_it_consistent():
    """The canvas drops ids it does not show from inside its observer: every observer then
    reads the final state last."""
    selection = Selection()
    selection.observe(lambda: selection.set([b for b in selection.boxes if b != 9],
                                            selection.relations))
    seen = observed(selection)
    selection.set([1, 9])
    assert selection.boxes == [1]
    assert seen[-1] == ([1], [])
