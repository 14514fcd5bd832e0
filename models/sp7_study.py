"""Run the SP7 validation study (sp7.study): the 41 test trajectories through models/sp7.py,
compared with their set-points (or recorded logs), with the statistics, the AET and MPET
tests and the plots in a report.

    python models/sp7_study.py --output sp7_study                 # all 41, on every core
    python models/sp7_study.py --output quick --trajectories TranslationZ RotationX --jobs 2
    python models/sp7_study.py --output robot --recorded logs/    # logs/<name>.csv

Exit status 0 when the study ran (the report says whether the tests accept H0), 2 on bad
arguments.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from sp7 import study  # noqa: E402
from sp7.trajectories import TEST_TRAJECTORIES  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--output", "-o", required=True, metavar="DIR",
                   help="folder for trajectories, results, plots and report.md")
    p.add_argument("--trajectories", nargs="+", metavar="NAME", default=None,
                   help="a subset of the 41 names (default: all), e.g. "
                        "TranslationX-RotationX-RotationZ")
    p.add_argument("--jobs", "-j", type=int, default=None,
                   help="parallel runs (default: the available cores)")
    p.add_argument("--recorded", metavar="DIR", default=None,
                   help="compare with recorded logs DIR/<name>.csv (time + 7 joint angles "
                        "[s, rad]) instead of the set-points")
    p.add_argument("--stop-time", type=float, default=None,
                   help="stop every run here [s] (default: the end of each trajectory)")
    args = p.parse_args(argv)
    unknown = [n for n in args.trajectories or [] if n not in TEST_TRAJECTORIES]
    if unknown:
        p.error(f"unknown trajectory {unknown[0]!r}; the names are "
                f"{', '.join(TEST_TRAJECTORIES[:3])}, ... (see sp7.trajectories)")
    if args.jobs is not None and args.jobs < 1:
        p.error("--jobs must be at least 1")
    try:
        summary = study.run_study(args.output, args.trajectories, args.jobs, args.recorded,
                                  args.stop_time)
    except (ValueError, OSError) as err:       # a bad log, an unwritable folder
        print(f"sp7_study: {err}", file=sys.stderr)
        return 2
    s, aet, mpet = summary["statistics"], summary["aet"], summary["mpet"]
    print(f"{len(summary['outcomes'])} trajectories: RMSE {s.rmse:.4f} deg, max "
          f"{s.max:.4f} deg; AET {'accepted' if aet.accepted else 'rejected'}, MPET "
          f"{'accepted' if mpet.accepted else 'rejected'}; report: "
          f"{os.path.join(args.output, 'report.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
