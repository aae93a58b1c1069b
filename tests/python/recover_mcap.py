#!/usr/bin/env python3
"""Messages a stream reader recovers from a cut MCAP file (a writer killed before finish).

Usage:
    python3 tests/python/recover_mcap.py FILE.mcap

Reads the file's records in order with `mcap`'s StreamReader (CRCs validated) until the
file ends or a record is cut, and prints one JSON object: the messages read per topic and
how the read ended, e.g. {"messages": {"/particles": 12}, "ended": "cut"}. Run by
crates/pm-io/tests/python_reader.rs. Exits 2 if the mcap module is missing.
"""

import json
import sys

try:
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader
except ImportError as exc:  # pragma: no cover - exercised when modules are missing
    print(
        f"recover_mcap: missing Python module {exc.name!r}: "
        "run `pip install -r tests/python/requirements.txt`",
        file=sys.stderr,
    )
    sys.exit(2)


def main() -> None:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    topics = {}
    counts = {}
    ended = "complete"
    with open(sys.argv[1], "rb") as f:
        try:
            for record in StreamReader(f, validate_crcs=True).records:
                if isinstance(record, Channel):
                    topics[record.id] = record.topic
                elif isinstance(record, Message):
                    topic = topics[record.channel_id]
                    counts[topic] = counts.get(topic, 0) + 1
        except Exception:  # the cut: EndOfFile or a truncated record
            ended = "cut"
    print(json.dumps({"messages": counts, "ended": ended}))


if __name__ == "__main__":
    main()
