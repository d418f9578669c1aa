"""The command line's rule for bad input, checked the same way everywhere: one line on stderr, no traceback."""


def assert_one_line_error(out: str, err: str, fragment: str) -> None:
    """Nothing on stdout; on stderr exactly one line, ``python -m scara: error: ...``, containing ``fragment``."""
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("python -m scara: error: ")
    assert fragment in lines[0], lines[0]
