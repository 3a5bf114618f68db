"""Invalid scenes raise SceneError with the command line's message."""

import subprocess

import pytest

import vermis
from conftest import ROOT

BOOK = (ROOT / "scenes" / "gait_n7_a4.ron").read_text()

MALFORMED = {
    # A syntax error: the list is not closed.
    "syntax": BOOK.replace("    )],\n", "    ),\n", 1),
    # A value the model refuses: a = N is not a gait.
    "resting": BOOK.replace("resting: 4", "resting: 7", 1),
    # A misspelt field.
    "unknown_field": BOOK.replace("mass: 1.0", "mas: 1.0", 1),
    # The typographic minus of a document, where RON needs the ASCII one.
    "unicode_minus": BOOK.replace("mass: 1.0", "mass: \u22121.0", 1),
    # A misspelt field inside an enum variant.
    "misspelt_in_variant": BOOK.replace("period: ", "perod: ", 1),
}


@pytest.mark.parametrize("kind", sorted(MALFORMED))
def test_errors_match_the_command_line(kind, cli, tmp_path):
    text = MALFORMED[kind]
    assert text != BOOK, "the edit found its pattern"
    path = tmp_path / f"{kind}.ron"
    path.write_text(text)
    done = subprocess.run([cli, "run", str(path), "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert done.returncode == 1
    with pytest.raises(vermis.SceneError) as raised:
        vermis.Scene.load(path)
    error = raised.value
    assert str(error) in done.stderr
    assert str(error).startswith(f"{path}:{error.line}:{error.column}: {error.field}: ")
    assert error.file == str(path) and error.reason in str(error)
    with pytest.raises(vermis.SceneError) as from_text:
        vermis.Scene.from_str(text, str(path))
    assert str(from_text.value) == str(error)


def test_the_errors_locate_their_field():
    with pytest.raises(vermis.SceneError) as raised:
        vermis.Scene.from_str(MALFORMED["resting"], "book.ron")
    error = raised.value
    line = next(i for i, l in enumerate(MALFORMED["resting"].splitlines(), 1) if "resting: 7" in l)
    assert (error.line, error.field) == (line, "worms[0].gait.resting")


def test_set_validates_and_loses_nothing():
    scene = vermis.Scene.from_str(BOOK, "book.ron")
    scene.set("worms[0].gait.amplitude", 0.2)
    assert "amplitude: 0.2" in scene.text
    with pytest.raises(vermis.SceneError) as raised:
        scene.set("worms[0].gait.resting", 9)
    assert raised.value.field == "worms[0].gait.resting"
    assert "amplitude: 0.2" in scene.text and "resting: 4" in scene.text
    with pytest.raises(vermis.SceneError) as missing:
        scene.set("worms[0].drag", 0.1)
    assert "not written out" in missing.value.reason
    scene.set("worms[0].gait.wave", "TailToHead")
    assert "wave: TailToHead" in scene.text
    with pytest.raises(TypeError):
        scene.set("duration", [1.0])


@pytest.mark.parametrize("character", ["\u2212", "\u00a0", "\u201c", "\u03b5", "\ufeff\u200b"])
def test_non_ascii_text_raises_scene_error_not_a_panic(character):
    text = BOOK.replace("mass: 1.0", f"mass: {character}1.0", 1)
    with pytest.raises(vermis.SceneError) as raised:
        vermis.Scene.from_str(text, "typed.ron")
    line = next(i for i, l in enumerate(text.splitlines(), 1) if f"mass: {character}" in l)
    assert (raised.value.line, raised.value.field) == (line, "worms[0].mass")
    assert "U+" in raised.value.reason
