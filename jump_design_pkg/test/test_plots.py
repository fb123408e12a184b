"""The paper's figures are drawn from the library into real PNG files."""

from jump_design_pkg import plots
def test_every_figure_is_written_as_png(tmp_path):
    paths = plots.write_all(str(tmp_path / "figs"))
    assert [p.name for p in paths] == list(plots.FIGURES)
    for path in paths:
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        assert len(data) > 20_000  # axes, curves and labels, not an empty canvas
