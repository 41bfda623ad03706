"""Every option is checked before any computation: a bad or inapplicable value stops with one line naming the
option, the value and what is allowed, exit code 2, no traceback and nothing written."""

import pytest

from comparisons.cli import build_parser, main

BAD = {
    "N negative": (["compare", "rayleigh-benard", "--N", "-5"], "--N", "-5"),
    "N zero": (["compare", "rayleigh-benard", "--N", "0"], "--N", "0"),
    "dt zero": (["compare", "rayleigh-benard", "--dt", "0"], "--dt", "0"),
    "h-dx zero": (["compare", "rayleigh-benard", "--h-dx", "0"], "--h-dx", "0"),
    "t-end negative": (["compare", "rayleigh-benard", "--t-end", "-1"], "--t-end", "-1"),
    "dx zero": (["compare", "tension", "--dx", "0"], "--dx", "0"),
    "the old --h for h/dx": (["compare", "tension", "--h", "3"], "--h-dx", "--h"),
    "dx negative": (["compare", "penetration", "--dx", "-1"], "--dx", "-1"),
    "threads negative": (["compare", "rayleigh-benard", "--threads", "-1"], "--threads", "-1"),
    "threads beyond the cores": (["run", "book-1.9-molecular-dynamics", "--threads", "99"], "--threads", "99"),
    "unknown figure": (["reproduce", "fig99"], "FIGURE", "fig99"),
    "scene without arguments": (["scene"], "SCENE", "--keys"),
    "bench sizes": (["bench", "--sizes", "-5"], "--sizes", "-5"),
    "bench threads": (["bench", "--threads", "0"], "--threads", "0"),
    "sweep under quick": (["compare", "rayleigh-benard", "--quick", "--sweep", "h"], "--sweep", "--quick"),
    "dx for rayleigh-benard": (["compare", "rayleigh-benard", "--dx", "1"], "--dx", "rayleigh-benard"),
    "speed for rayleigh-benard": (["compare", "rayleigh-benard", "--speed", "1"], "--speed", "rayleigh-benard"),
    "speed for tension": (["compare", "tension", "--speed", "1"], "--speed", "tension"),
    "keys with a scene": (["scene", "book-1.9-molecular-dynamics", "--keys", "fd"], "--keys", "book-1.9"),
}


@pytest.mark.parametrize("argv, option, value", BAD.values(), ids=BAD.keys())
def test_a_bad_option_is_one_line_and_exit_2(argv, option, value, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(argv)  # an OptionError returns 2
    except SystemExit as stop:  # argparse exits with 2
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert option in err and value in err
    assert list(tmp_path.iterdir()) == []  # nothing made, not even runs/


def _error(argv, capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    return err


def test_json_that_is_a_folder(tmp_path, capsys):
    err = _error(["compare", "rayleigh-benard", "--quick", "--json", str(tmp_path), "--out", str(tmp_path / "o")],
                 capsys)
    assert "--json" in err and "folder" in err


def test_out_that_is_a_file_or_read_only(tmp_path, capsys):
    afile = tmp_path / "a-file"
    afile.write_text("x")
    assert "is a file" in _error(["compare", "tension", "--quick", "--out", str(afile)], capsys)
    assert "read-only" in _error(["compare", "tension", "--quick", "--out", "/proc/spamcv/out"], capsys)


def test_rescore_of_an_empty_folder(tmp_path, capsys):
    err = _error(["compare", "rayleigh-benard", "--rescore", "--out", str(tmp_path)], capsys)
    assert "--rescore" in err and "comparison.json" in err


def test_a_scene_file_that_is_not_utf8(tmp_path, capsys):
    path = tmp_path / "latin1.toml"
    path.write_bytes(b'[scene]\nname = "caf\xe9"\n')
    err = _error(["scene", str(path)], capsys)
    assert "UTF-8" in err and str(path) in err


def test_the_exit_codes_are_in_the_help():
    text = build_parser().format_help()
    for code in ("0", "2", "3", "130"):
        assert f"{code} " in text.split("exit codes:")[1]


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.startswith("spamcv ")
