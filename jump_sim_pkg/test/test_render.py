"""The filmstrip of --render, from a real local run (MuJoCo's offscreen renderer, osmesa)."""

from jump_design_pkg import convert as design_convert
from jump_design_pkg import model
from jump_msgs_defs.msg import Design as DesignMsg
from jump_sim_pkg.ros import convert
from jump_sim_pkg.core.jump import SimConfig, run_jump
from jump_sim_pkg.core.render import frame_times, render_jump


def test_filmstrip_has_every_phase_up_to_settled(tmp_path):
    # The hard corner: 1 cm leg, light body, high jump. The run ends the moment it settles,
    # before any sample at t_settled: the settled frame was once missing for it.
    design = design_convert.fill_design_msg(
        DesignMsg(), model.solve_design(0.01, jump_rate=3.0, mass_rate=0.2)[0], 0, "render")
    outcome = run_jump(convert.robot_from_design(design), SimConfig(sample_period=0.0))
    sim = convert.result_to_dict(convert.result_msg(outcome, design))
    report = {"design": design_convert.design_msg_to_dict(design), "sim": sim}
    path = tmp_path / "jump.png"
    rerun, frames = render_jump(report, str(path))
    assert rerun.h_max == outcome.h_max  # the same run: deterministic
    wanted = frame_times(sim)
    assert [label for label, _ in frames] == [label for label, _ in wanted]
    assert frames[-1][0] == "settled"
    # each at (or just after) its time; the re-run samples, which moves its steps by a fraction
    # of one before touchdown, and so t_settled
    slack = sim["settings"]["timestep"]
    for (label, t), (_, t_wanted) in zip(frames, wanted):
        assert t_wanted - slack <= t < t_wanted + 0.01 * sim["sim_time"], label
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_video_has_a_frame_every_thirtieth_of_a_second_of_its_slow_motion(tmp_path):
    import imageio.v3 as iio
    import numpy as np

    from jump_sim_pkg.core.render import VIDEO_FPS, VIDEO_HEIGHT, VIDEO_WIDTH

    design = design_convert.fill_design_msg(
        DesignMsg(), model.solve_design(0.01, jump_rate=0.92, mass_rate=1.9)[0], 0, "video")
    outcome = run_jump(convert.robot_from_design(design), SimConfig())
    sim = convert.result_to_dict(convert.result_msg(outcome, design))
    report = {"design": design_convert.design_msg_to_dict(design), "sim": sim}
    slow = 20.0
    for suffix in (".mp4", ".gif"):
        path = tmp_path / f"jump{suffix}"
        rerun, frames = render_jump(report, str(path), slow)
        assert rerun.h_max == outcome.h_max
        times = [t for _, t in frames]
        period = 1.0 / (VIDEO_FPS * slow)  # [s] of sim time a frame
        # a frame at (or a sample after) each period of sim time, to the run's end
        assert times[-1] >= outcome.sim_time - period and len(times) >= outcome.sim_time / period
        assert all(b >= a for a, b in zip(times, times[1:]))
        assert {label for label, _ in frames} >= {"crouched", "stroke", "flight", "landing"}
        video = iio.imread(path, index=None)
        if suffix == ".gif":  # a GIF merges frames that repeat
            assert video.shape[1:3] == (VIDEO_HEIGHT, VIDEO_WIDTH)
            continue
        assert video.shape == (len(frames), VIDEO_HEIGHT, VIDEO_WIDTH, 3)  # every frame
        # the robot moves in flight: frames a tenth of the run apart differ
        flight = [k for k, (label, _) in enumerate(frames) if label == "flight"]
        step = max(1, len(frames) // 10)
        a, b = flight[0], min(flight[0] + step, flight[-1])
        assert np.abs(video[a].astype(int) - video[b].astype(int)).max() > 100
