"""The ``analyse_bag`` command line (analysis/analyse_bag is a shim that calls ``main``)."""
import argparse
import logging
import os
import sys

USAGE_EXAMPLES = """examples:
  analyse_bag results/test2.bag results/test2        one bag into results/test2/
  analyse_bag ~/.ros/bags/ results/                  every *.bag, *.bag.active into results/<bagname>/
  analyse_bag --summary results/ results/summary.md  Tests 1-4 next to the thesis's numbers

Each analysed bag gets pagerank.png, task_utility.png, nearest_neighbour.png,
trust_<agent>.png, report.md and metrics.json. A bag from a run stopped early
(NAME.bag.active, or a .bag without index) is read from a reindexed copy; the
original file is left as it is."""


def parse_args(argv=None):
    p = argparse.ArgumentParser(
        prog='analyse_bag', formatter_class=argparse.RawDescriptionHelpFormatter,
        description='Turn a recorded adaptive_autonomy run (rosbag) into figures, tables and a '
                    'Markdown report, or summarise Tests 1-4 against the thesis.',
        epilog=USAGE_EXAMPLES)
    p.add_argument('input', metavar='BAG_OR_FOLDER',
                   help='a .bag / .bag.active file or a folder of them; with --summary the '
                        'results folder holding test1..test4/metrics.json')
    p.add_argument('output', metavar='OUTDIR',
                   help='output folder; with --summary the summary Markdown file')
    p.add_argument('--summary', action='store_true',
                   help='write the Tests 1-4 summary from INPUT/test1..test4/metrics.json to OUTPUT')
    p.add_argument('--dt', type=float, default=1.0,
                   help='time step of the nearest-neighbour grid in seconds (default 1.0)')
    p.add_argument('-q', '--quiet', action='store_true', help='print errors only')
    args = p.parse_args(argv)
    if not args.dt > 0:
        p.error('--dt must be > 0, got %r' % args.dt)
    return args


def main(argv=None):
    args = parse_args(argv)
    logging.basicConfig(level=logging.ERROR if args.quiet else logging.INFO,
                        format='analyse_bag: %(levelname)s: %(message)s')
    logging.getLogger('rospy').setLevel(logging.WARNING)   # rosbag imports rospy, which chatters
    if args.summary:
        from analysis.report import write_summary
        if not os.path.isdir(args.input):
            sys.stderr.write('analyse_bag: no such results folder: %s\n' % args.input)
            return 2
        write_summary(args.input, args.output)
        if not args.quiet:
            print('wrote %s' % args.output)
        return 0
    from analysis.pipeline import analyse_path
    if not os.path.exists(args.input):
        sys.stderr.write('analyse_bag: no such bag or folder: %s\n' % args.input)
        return 2
    done = analyse_path(args.input, args.output, args.dt)
    if not done:
        sys.stderr.write('analyse_bag: no *.bag or *.bag.active in %s\n' % args.input)
        return 1
    failed = 0
    for bag, out, err in done:
        if err:
            failed += 1
            sys.stderr.write('analyse_bag: FAILED %s: %s\n' % (bag, err))
        elif not args.quiet:
            print('%s -> %s/report.md' % (bag, out))
    return 1 if failed else 0
