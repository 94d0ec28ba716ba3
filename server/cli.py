"""`mlrl-lab`: serve the lab (REST + dashboard + 3D viewer), or list the scenarios."""

from __future__ import annotations

import argparse
import dataclasses
import signal
import socket
import sys
from collections.abc import Sequence
from pathlib import Path
from types import FrameType

import scenarios
from server.config import Settings


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of `mlrl-lab`."""
    defaults = Settings()
    parser = argparse.ArgumentParser(prog="mlrl-lab", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    serve = commands.add_parser("serve", help="start the lab server and print the dashboard URL")
    serve.add_argument("--host", default=defaults.host, help="address to bind (default %(default)s)")
    serve.add_argument("--port", type=int, default=defaults.port, help="REST and dashboard port (0 = any free)")
    serve.add_argument("--viewer-port", type=int, default=defaults.viewer_port, help="3D viewer port (0 = any free)")
    serve.add_argument("--scenario", default=defaults.scenario, help="scenario to load first")
    serve.add_argument("--seed", type=int, default=defaults.seed, help="seed of the first experiment")
    serve.add_argument("--runs-dir", type=Path, default=defaults.runs_dir, help="folder for runs and checkpoints")
    serve.add_argument("--no-autolearn", action="store_true", help="wait for a start command before learning")
    serve.add_argument(
        "--learning-scale",
        type=float,
        default=defaults.learning_scale,
        help="factor on the scenario's learning steps, e.g. 0.02 for a quick look (default %(default)s)",
    )

    commands.add_parser("list", help="list the scenarios, one line each")

    bench = commands.add_parser("bench", help="measure world, sensing, learning and rendering throughput")
    bench.add_argument("--json", action="store_true", help="print the figures as one JSON object on the last line")
    bench.add_argument(
        "--steps",
        type=int,
        default=20_000,
        help="control steps of the learning pipeline measured, in 20 stretches after one more of warm-up",
    )
    bench.add_argument(
        "--breakdown", action="store_true", help="also time each part of a learning step inside the loop (~30 s)"
    )
    return parser


def list_scenarios() -> int:
    """Print one line per scenario: name, paper section, title, tasks."""
    for s in scenarios.list_scenarios():
        print(f"{s.name:<12} {s.section:<4} {s.title}  (tasks: {', '.join(s.tasks) or 'none'})")
    return 0


def _bind(host: str, port: int) -> socket.socket:
    # Bind here rather than in uvicorn so that port 0 works and the printed URL carries the real port.
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((host, port))
    sock.set_inheritable(True)
    return sock


def _exit_on_sigterm(signum: int, frame: FrameType | None) -> None:
    # uvicorn re-raises the signal it shut down on; turning it into SystemExit lets `finally` stop the worker.
    raise SystemExit(0)


def serve(settings: Settings) -> int:
    """Run the lab until SIGINT or SIGTERM, then stop the worker and the viewer."""
    import uvicorn

    from server.app import create_app
    from server.lab import Lab
    from server.viewer import Viewer  # imported late: viser starts threads, `mlrl-lab list` needs none

    try:
        sock = _bind(settings.host, settings.port)
    except OSError as exc:
        print(f"mlrl-lab: cannot bind --host {settings.host} --port {settings.port}: {exc}", file=sys.stderr)
        return 2
    settings = dataclasses.replace(settings, port=sock.getsockname()[1])
    signal.signal(signal.SIGTERM, _exit_on_sigterm)

    viewer = Viewer(host=settings.host, port=settings.viewer_port)
    lab = Lab(settings, viewer_url=f"http://{settings.host}:{viewer.port}/")
    lab.add_snapshot_listener(viewer.update)
    lab.add_structure_listener(viewer.set_structure)
    viewer.on_command(lab.handle_command)
    try:
        lab.start()
        server = uvicorn.Server(uvicorn.Config(create_app(settings, lab), log_level="info"))
        print(f"MLRL Lab dashboard: {settings.dashboard_url}", flush=True)
        server.run(sockets=[sock])
    except KeyboardInterrupt:
        pass
    finally:
        lab.stop()
        viewer.stop()
        sock.close()
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `mlrl-lab` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command == "list":
        return list_scenarios()
    if args.command == "bench":
        import json

        from server import bench

        if args.steps < bench.STRETCHES:
            parser.error(f"--steps: need at least {bench.STRETCHES} (one per stretch), got {args.steps}")
        figures = bench.run(args.steps)
        if args.breakdown:
            from server import bench_steps

            figures.update({k: round(v, 2) for k, v in bench_steps.run().items()})
        print(bench.summary(figures), flush=True)
        if args.json:
            print(json.dumps(figures))
        return 0
    if args.scenario not in scenarios.SCENARIO_NAMES:
        parser.error(f"--scenario: unknown scenario {args.scenario!r}; allowed: {', '.join(scenarios.SCENARIO_NAMES)}")
    settings = Settings(
        host=args.host,
        port=args.port,
        viewer_port=args.viewer_port,
        scenario=args.scenario,
        seed=args.seed,
        runs_dir=args.runs_dir,
        autolearn=not args.no_autolearn,
        learning_scale=args.learning_scale,
    )
    return serve(settings)


if __name__ == "__main__":
    sys.exit(main())
