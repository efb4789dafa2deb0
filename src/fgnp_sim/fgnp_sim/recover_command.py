"""
`ros2 run fgnp_sim recover BAG`: rebuild a bag whose recorder was killed (SIGKILL, power).

A killed recorder leaves an `.mcap` without its summary and no `metadata.yaml`: rosbags refuses
the bag and mcap's indexed reader cannot read it. This reads the file as far as it is whole
(the recorder puts a whole chunk on disk every second, so at most the last second is lost)
and writes a complete bag in its place, as `ros2 bag reindex` does for rosbag2's own.
"""

import argparse
import sys

from .bag import recover, RecoverError


def main(argv=None):
    """Recover the bag named on the command line; exit 0, or 2 with one line."""
    parser = argparse.ArgumentParser(prog='ros2 run fgnp_sim recover',
                                     description='Rebuild a killed recording into a bag.')
    parser.add_argument('bag', help='the bag directory the killed recorder wrote')
    options = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        counts = recover(options.bag)
    except (RecoverError, OSError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    total = sum(counts.values())
    print(f'recovered {options.bag}: {total} messages on {len(counts)} topics')
    for topic, count in sorted(counts.items()):
        print(f'  {topic}: {count}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
