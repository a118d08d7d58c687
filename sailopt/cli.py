"""The ``sailopt`` command line. Exit codes: 0 success; 1 a check failed or a solver did not
converge (the result is written and says so); 2 unusable input (message names the field)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ._version import __version__
from .errors import SailoptError, StudyInputError


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage mistake as exit code 2 with one line, like every input error."""

    def error(self, message: str):  # noqa: D401
        self.print_usage(sys.stderr)
        raise StudyInputError(message, "sailopt")


def _cmd_validate(args) -> int:
    from .config.loader import load_study

    for path in args.study:
        study = load_study(path)
        if getattr(study, "station", None) is not None:  # a design result, read as run reads it
            from .studies.registry import study_dir
            from .studies.simulate import resolved_study

            resolved_study(study, study_dir(path))
        print(f"{path}: valid {study.kind} study '{study.name}'")
    return 0


def _cmd_run(args) -> int:
    from .api import check_execution_options, load_study, run

    check_execution_options(args.workers, args.scheduler)
    study = load_study(args.study)
    if args.scheduler:  # probed and connected within seconds, before the study computes anything
        from .studies.dask_client import check_scheduler

        check_scheduler(args.scheduler)
    result = run(study, out=args.out if args.out else Path("results") / study.name,
                 study_path=args.study, quiet=args.quiet, resume=args.resume,
                 workers=args.workers, scheduler=args.scheduler, out_option="--out")
    print(result.summary)
    print(f"result written to {result.path}")
    if not result.ok:
        for f in result.failures:
            print(f"FAILED: {f}", file=sys.stderr)
        return 1
    return 0


def _cmd_report(args) -> int:
    import json

    from .reports.document import regenerate_report
    from .studies.ownership import MARKER_NAME, OutputLock, is_owned

    d = Path(args.result_dir)
    if not (d / "result.json").is_file():
        raise StudyInputError("no result.json in this folder", str(d))
    if args.out:  # the result folder is only read; the report goes elsewhere
        try:
            written = regenerate_report(d, args.out)
        except StudyInputError:
            raise
        except (json.JSONDecodeError, KeyError, ValueError, TypeError, AttributeError,
                IndexError) as exc:
            raise StudyInputError(f"result.json is not a usable sailopt result ({exc!r})",
                                  str(d)) from None
        except OSError as exc:
            raise StudyInputError(f"cannot write the report ({exc.strerror})", "--out") from None
        print(f"report written to {args.out}: {', '.join(p.name for p in written)}")
        return 0
    if not is_owned(d):
        raise StudyInputError(f"not a result folder written by sailopt (no {MARKER_NAME} marker, "
                              "or a symbolic link); sailopt writes reports only into its own "
                              "result folders", str(d))
    try:
        with OutputLock(d.resolve(), option=str(d)):
            written = regenerate_report(d)
    except (json.JSONDecodeError, KeyError, ValueError, TypeError, AttributeError,
            IndexError) as exc:
        raise StudyInputError(f"result.json is not a usable sailopt result ({exc!r})",
                              str(d)) from None
    print(f"report regenerated: {', '.join(p.name for p in written)}")
    return 0


def _cmd_compare(args) -> int:
    from .reports.compare import compare

    text, written = compare(args.results, None if args.no_html else args.html)
    print(text)
    if written is not None:
        print(f"comparison page written to {written}")
    return 0


def _cmd_schema(args) -> int:
    from .config.schema import fields_markdown, schema_text, write_schemas
    from .config.studies import STUDY_KINDS

    allowed = [*STUDY_KINDS, "all", "fields"]
    if args.kind not in allowed:
        raise StudyInputError(f"{args.kind!r} is not a study kind; allowed: "
                              f"{', '.join(allowed)}", "KIND")
    if args.kind == "all":
        if not args.out:
            raise StudyInputError("'all' writes one file per kind: give the folder", "--out")
        for path in write_schemas(args.out):
            print(f"written: {path}")
        return 0
    text = fields_markdown() if args.kind == "fields" else schema_text(args.kind)
    if args.out:
        from .studies.results import atomic_write_text

        atomic_write_text(Path(args.out), text)
        print(f"written: {args.out}")
    else:
        sys.stdout.write(text)
    return 0


def _cmd_regenerate(args) -> int:
    """Re-run every study of a folder into results/<name>, the shipped results' one command."""
    studies = sorted(Path(args.studies).glob("*.yaml"))
    if not studies:
        raise StudyInputError(f"--studies: no *.yaml study files in {args.studies!r}")
    from .config.loader import load_study

    names: dict[str, Path] = {}
    for path in studies:  # every study is read first: a clash is refused before anything runs
        name = load_study(path).name
        if name in names:
            raise StudyInputError(f"{path.name} and {names[name].name} both have name {name!r}; "
                                  "each would replace the other's result", "--studies")
        names[name] = path
    worst = 0
    for path in studies:
        ns = argparse.Namespace(study=str(path), out=None, quiet=True, resume=False,
                                workers=None, scheduler=None)
        print(f"== {path.name}")
        worst = max(worst, _cmd_run(ns))
    return worst


def _cmd_check(args) -> int:
    from .studies.certificate import certify, format_checks

    checks, result = certify(args.result_dir)
    study = result.get("study")
    name = study.get("name", "?") if isinstance(study, dict) else "?"
    print(f"certificate of {str(name)[:40]} ({str(result.get('kind'))[:40]}):")
    print(format_checks(checks))
    return 0 if all(c.ok for c in checks) else 1


def _cmd_verify(args) -> int:
    from .studies.points import Execution
    from .studies.verification import summary_lines, verify, write_report

    if args.workers is not None and args.workers < 1:
        raise StudyInputError("--workers must be at least 1", "--workers")
    report = verify(args.result_dir, quick=args.quick, point=args.point,
                    rate_limited=not args.no_rate_limit,
                    execution=Execution(quiet=args.quiet, workers=args.workers))
    print("\n".join(summary_lines(report)))
    if args.out:
        written = write_report(report, args.out)
        print(f"written: {', '.join(str(p) for p in written)}")
    for reason in report.verdict.reasons:
        print(f"FAILED: {reason}", file=sys.stderr)
    return 0 if report.holds else 1


def _cmd_bench(args) -> int:
    from .bench import format_benchmarks, run_benchmarks, to_json
    from .studies.results import atomic_write_text

    report = run_benchmarks(args.only, quick=args.quick)
    text = to_json(report)
    if args.json:
        atomic_write_text(Path(args.json), text)
    print(format_benchmarks(report))
    return 0 if all(r["status"] == "ok" for r in report["results"].values()) else 1


def _cmd_platform(args) -> int:
    from .studies.platform_calc import run_platform_calculator

    return run_platform_calculator(args)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="sailopt", description=" ".join(__doc__.split()))
    p.add_argument("--version", action="version", version=f"sailopt {__version__}")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)

    v = sub.add_parser("validate", help="check study files without running them")
    v.add_argument("study", nargs="+", help="study YAML file(s)")
    v.set_defaults(func=_cmd_validate)

    r = sub.add_parser("run", help="run a study and write its result directory")
    r.add_argument("study", help="study YAML file")
    r.add_argument("--out", help="result directory (default results/<study name>)")
    r.add_argument("--quiet", action="store_true", help="no progress output")
    r.add_argument("--resume", action="store_true",
                   help="reuse the points of an interrupted or earlier run; compute only the rest")
    r.add_argument("--workers", type=int, help="run the points on a local Dask cluster of N workers")
    r.add_argument("--scheduler", help="run the points on an existing Dask scheduler (address)")
    r.set_defaults(func=_cmd_run)

    rp = sub.add_parser("report", help="regenerate report.html / report.md of a result directory")
    rp.add_argument("result_dir", help="a result directory written by 'sailopt run'")
    rp.add_argument("--out", help="write report.md, report.html and the figures into this "
                    "folder instead (the result folder is only read)")
    rp.set_defaults(func=_cmd_report)

    cp = sub.add_parser("compare", help="key figures, design values and power curves of "
                        "several results side by side (terminal table and an HTML page)")
    cp.add_argument("results", nargs="+", metavar="RESULT", help="result directories")
    cp.add_argument("--html", default="compare.html",
                    help="the HTML page with the power curves overlaid (default compare.html)")
    cp.add_argument("--no-html", action="store_true", help="only print the table")
    cp.set_defaults(func=_cmd_compare)

    sc = sub.add_parser("schema", help="JSON Schema of a study kind (for editors), or the "
                        "field reference", description="KIND: a study kind (its JSON Schema), "
                        "'all' (every kind's schema into the --out folder) or 'fields' (the "
                        "Markdown reference of every field, docs/fields.md).")
    sc.add_argument("kind", metavar="KIND", help="a study kind, 'all' or 'fields'")
    sc.add_argument("--out", help="write here instead of printing (a folder for 'all')")
    sc.set_defaults(func=_cmd_schema)

    g = sub.add_parser("regenerate", help="re-run every study in a folder into results/<name>")
    g.add_argument("--studies", default="studies", help="folder of study files (default studies)")
    g.set_defaults(func=_cmd_regenerate)

    c = sub.add_parser("check", help="re-check a result independently (exit 0 only if all hold)")
    c.add_argument("result_dir", help="a result directory written by 'sailopt run'")
    c.set_defaults(func=_cmd_check)

    vf = sub.add_parser("verify", help="run a design result in the consistent 3-D model and "
                        "judge it (exit 0 holds, 1 does not hold, 2 not a design result)")
    vf.add_argument("result_dir", help="a design or Pareto result directory")
    vf.add_argument("--quick", action="store_true", help="steady runs only")
    vf.add_argument("--out", help="write verification.json and verification_bins.csv here "
                    "(never into the result folder)")
    vf.add_argument("--point", type=int, help="a Pareto result's point index (default: chosen)")
    vf.add_argument("--workers", type=int, help="run the runs on a local Dask cluster")
    vf.add_argument("--quiet", action="store_true", help="no progress output")
    vf.add_argument("--no-rate-limit", action="store_true",
                    help="apply the windage command at once (no actuator rate limit)")
    vf.set_defaults(func=_cmd_verify)

    b = sub.add_parser("bench", help="run the benchmark suite and print/save JSON")
    b.add_argument("--json", help="also write the JSON report to this file")
    b.add_argument("--only", nargs="+", help="run only these benchmarks")
    b.add_argument("--quick", action="store_true", help="shorter runs (for a smoke test)")
    b.set_defaults(func=_cmd_bench)

    k = sub.add_parser(
        "platform", help="six-leg platform kinematics and statics calculator",
        description="Pose: upper centroid position X Y Z (m, base frame, origin at the lower "
        "centroid, Z up) and roll pitch yaw (deg, R = Rz(yaw)·Ry(pitch)·Rx(roll)). Wrench on the "
        "upper platform about its centroid, base frame (N, N·m). Leg force > 0 = compression.")
    k.add_argument("--a", type=float, required=True, help="upper triangle side a (m)")
    k.add_argument("--b", type=float, required=True, help="lower triangle side b (m)")
    k.add_argument("--height", type=float, required=True, help="home height H (m)")
    k.add_argument("--home-yaw", type=float, default=60.0, help="upper triangle home yaw (deg)")
    k.add_argument("--pose", type=float, nargs=6, metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"))
    k.add_argument("--wrench", type=float, nargs=6, metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"))
    k.add_argument("--json", action="store_true", help="print JSON instead of a table")
    k.set_defaults(func=_cmd_platform)
    return p


class _LineEnds:
    """stderr as the progress output sees it, remembering whether the last text written ended
    its line: a run that fails while a progress line is open gets that line ended before its
    error message, which then starts on a line of its own."""

    def __init__(self, stream):
        self._stream = stream
        self.open = False

    def write(self, text: str) -> int:
        n = self._stream.write(text)
        if text:
            self.open = not text.endswith("\n")
        return n

    def end_line(self) -> None:
        if self.open:
            self._stream.write("\n")
            self._stream.flush()
            self.open = False

    def __getattr__(self, name):
        return getattr(self._stream, name)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    err = sys.stderr
    lines = sys.stderr = _LineEnds(err)
    try:
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        return args.func(args)
    except SailoptError as exc:
        lines.end_line()
        print(f"error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        lines.end_line()
        print("interrupted; no result was written", file=sys.stderr)
        return 130
    except BaseException:
        lines.end_line()  # the traceback starts on a line of its own
        raise
    finally:
        sys.stderr = err


if __name__ == "__main__":
    sys.exit(main())
