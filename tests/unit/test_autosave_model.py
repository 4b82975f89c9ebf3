"""The autosave model (labelimg_rel/autosave.py): one source of truth, the preference store,
tested without a window or QSettings."""

from labelimg_rel.autosave import DEFAULT, KEY, Autosave


class DictStore:
    def __init__(self) -> None:
        self.values: dict[str, bool] = {}
        self.writes = 0

    def flag(self, key: str, default: bool) -> bool:
        return self.values.get(key, default)

    def set_flag(self, key: str, value: bool) -> None:
        self.values[key] = value
        self.writes += 1


def test_autosave_is_on_when_never_set():
    assert DEFAULT is True
    assert Autosave(DictStore()).on is True


def test_turning_autosave_off_writes_the_preference_and_tells_observers():
    store = DictStore()
    autosave = Autosave(store)
    seen: list[bool] = []
    autosave.observe(seen.append)
    assert autosave.set(False) is True
    assert store.values[KEY] is False and seen == [False]
    assert autosave.on is False and not autosave


def test_setting_the_value_it_has_writes_nothing_and_tells_nobody():
    store = DictStore()
    autosave = Autosave(store)
    seen: list[bool] = []
    autosave.observe(seen.append)
    assert autosave.set(True) is False
    assert store.writes == 0 and seen == []


def test_the_model_reads_the_store_so_they_never_disagree():
    store = DictStore()
    autosave = Autosave(store)
    store.values[KEY] = False  # another writer of the same preference
    assert autosave.on is False
    assert Autosave(store).on is False  # the next window starts from it too
