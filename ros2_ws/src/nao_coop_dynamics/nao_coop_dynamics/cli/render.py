"""``nao-coop [--robot R] render BAG --out arms.gif|arms.mp4``: an animation of a recorded run
(NAO's, or a described robot's: the bag's joint_states name its URDF's joints).

GIF through Pillow; MP4 through the ffmpeg that the ``imageio-ffmpeg`` wheel ships.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

from nao_coop_kinematics.cli.support import UsageError, naming


def save(anim, out: pathlib.Path, fps: float, frames: int | None = None, progress: bool = False) -> None:
    """Write the animation; the writer from the suffix (.gif or .mp4); with ``progress``, a bar
    over its ``frames`` on stderr (tqdm)."""
    suffix = out.suffix.lower()
    if suffix == ".gif":
        from matplotlib.animation import PillowWriter

        writer = PillowWriter(fps=fps)
    elif suffix == ".mp4":
        import matplotlib
        from matplotlib.animation import FFMpegWriter

        try:
            import imageio_ffmpeg
        except ImportError:
            raise UsageError(
                "an MP4 needs the imageio-ffmpeg package (pip install imageio-ffmpeg); or write a .gif"
            ) from None
        matplotlib.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
        writer = FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    else:
        raise UsageError(f"--out {out}: the suffix must be .gif or .mp4")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=frames, desc="render", unit="frame", leave=False)
    try:
        callback = (lambda i, n: bar.update(1)) if bar is not None else None
        anim.save(str(out), writer=writer, dpi=90, progress_callback=callback)
    except OSError as error:
        raise UsageError(f"cannot write {out}: {error.strerror or error}") from None
    finally:
        if bar is not None:
            bar.close()


def run(args: argparse.Namespace) -> int:
    """Animate ``args.bag`` into ``args.out``: NAO's run, or a described robot's (``--robot``)."""
    from nao_coop_dynamics.bags.reader import BagFormatError, read_messages
    from nao_coop_dynamics.bags.series import run_series
    from nao_coop_dynamics.report.render import animation
    from nao_coop_kinematics.cli.robot_options import nodes_robot

    out = pathlib.Path(args.out)
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise UsageError(f"--out {out}: the suffix must be .gif or .mp4")
    if not 0 < args.fps <= 60:
        raise UsageError(f"--fps must be in (0, 60], got {args.fps:g}")
    if not args.speed > 0:
        raise UsageError(f"--speed must be positive, got {args.speed:g}")
    robot = nodes_robot(args, "render")  # the bag's robot, as its nodes named it
    if robot and (args.params_file or getattr(args, "config", None)):
        raise UsageError(
            f"render --robot {args.robot}: its object is its description's; --params-file and --config are NAO's"
        )
    arms, who = (_pair_arms(robot), f"{robot}'s arms") if robot else (_nao_arms(args), "NAO's arms")
    try:
        series = run_series(list(read_messages(args.bag)), list(arms.joint_names))
    except (BagFormatError, ValueError) as error:
        raise UsageError(naming(args.bag, error)) from None
    title = f"{pathlib.Path(args.bag).name}: {who} and the object, from the front and from above"
    _, anim, frames = animation(series, arms, fps=args.fps, speed=args.speed, title=title)
    save(anim, out, args.fps, frames, progress=sys.stderr.isatty())
    print(
        f"wrote {out}: {frames} frames, {series.t[-1]:.2f} s of run at {args.speed:g}x, "
        f"{len(series.segments)} scheme segments"
    )
    return 0


def _nao_arms(args):
    from nao_coop_dynamics.report.render_arms import NaoArms
    from nao_coop_kinematics.model.config_io import load_robot_config
    from nao_coop_kinematics.model.model import build_model
    from nao_coop_kinematics.runtime.params_file import load_suite_object
    from nao_coop_kinematics.viz.scene import Scene

    config = load_robot_config(getattr(args, "config", None))
    model = build_model(config)
    suite = load_suite_object(args.params_file)
    return NaoArms(config, Scene(config, model, suite.box(config, model)))


def _pair_arms(robot: str):
    from nao_coop_dynamics.report.render_arms import PairArms
    from nao_coop_kinematics.runtime.suite_robot import load_described_robot

    return PairArms(load_described_robot(robot))


def register(subparsers) -> None:
    """Add ``render`` to the ``nao-coop`` subparsers."""
    parser = subparsers.add_parser("render", help="animate a recorded bag: two views, the scheme and its switches")
    parser.add_argument("bag", help="the rosbag2 directory")
    parser.add_argument("--out", required=True, help="the animation to write: .gif or .mp4")
    parser.add_argument("--fps", type=float, default=15.0, help="frames per second (default 15)")
    parser.add_argument("--speed", type=float, default=1.0, help="run seconds per video second (default 1)")
    parser.add_argument("--params-file", help="suite parameters the run used (default: config/suite.yaml)")
    parser.set_defaults(run=run, any_robot=True)
