"""Reads lcm-logger files (the LCM log format: per event a sync word
0xEDA1DA01, event number, timestamp, channel and data lengths, channel,
data) for the integration tests."""
import struct
import sys

SYNC = 0xEDA1DA01


def events(path):
    """Yields (channel, data) for every event of the log at path."""
    with open(path, "rb") as f:
        while True:
            head = f.read(28)
            if len(head) < 28:
                return
            sync, _num, _ts, clen, dlen = struct.unpack(">IqqII", head)
            if sync != SYNC:
                raise ValueError("%s: bad sync word" % path)
            channel = f.read(clen).decode()
            yield channel, f.read(dlen)


def last(path, channel):
    """The data of the last event on channel, or None."""
    found = None
    for ch, data in events(path):
        if ch == channel:
            found = data
    return found


if __name__ == "__main__":
    # lcmlog.py LOG CHANNEL: how many events, and the last one's length
    n = sum(1 for ch, _ in events(sys.argv[1]) if ch == sys.argv[2])
    d = last(sys.argv[1], sys.argv[2])
    print(n, len(d) if d is not None else 0)
