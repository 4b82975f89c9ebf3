"""Alt+F then P only highlighted 'Load Robot Poses…' (Previous Image had &P too) and S chose
between Save and Change Save Dir: a letter two items of one menu share does not trigger
either, so the key looked dead. Within each menu (and the menu bar) every underlined letter
is now unique."""

from collections import defaultdict

from PyQt5.QtWidgets import QMenu

from labelimg_rel.gui.shortcuts_help import plain


def mnemonic(text: str) -> str | None:
    i = text.replace("&&", "").find("&")
    rest = text.replace("&&", "")
    return rest[i + 1].lower() if 0 <= i < len(rest) - 1 else None


def clashes(menu: QMenu) -> dict[str, list[str]]:
    seen: dict[str, list[str]] = defaultdict(list)
    for act in menu.actions():
        if act.isSeparator():
            continue
        letter = mnemonic(act.text())
        if letter:
            seen[letter].append(plain(act.text()))
        sub = act.menu()
        if isinstance(sub, QMenu):
            for k, v in clashes(sub).items():
                seen["sub " + k] += v
    return {k: v for k, v in seen.items() if len(v) > 1}


def test_each_menu_letter_opens_one_item(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    bar = window.menuBar()
    found = {}
    for act in bar.actions():
        menu = act.menu()
        if isinstance(menu, QMenu):
            found.update({f"{plain(menu.title())}: {k}": v for k, v in clashes(menu).items()})
    assert found == {}
    tops = [mnemonic(a.text()) for a in bar.actions() if mnemonic(a.text())]
    assert len(tops) == len(set(tops))
