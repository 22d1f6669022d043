#!/usr/bin/env python3
"""A subscriber of the fluidbed-mr stream in plain Python (pyzmq, numpy): docs/stream.md in code.

Connects to `simulate --publish ENDPOINT`, subscribes to the topics asked for (then to `end`),
decodes and checks every message as the project's own subscribers do (header, parts, array
sizes, per-topic sequence numbers, the end totals), and prints one summary line.

    python3 docs/examples/subscriber.py ipc:///tmp/bed.ipc --topics frame,mr &
    build/bin/simulate --scene scenes/quick_mr.toml --publish ipc:///tmp/bed.ipc --wait 1

Exit codes: 0 the stream was complete and consistent; 4 a protocol error (gap, malformed message,
totals that disagree, an aborted run, a silence longer than --timeout-s); 2 bad arguments.
"""
import argparse
import struct
import sys

import numpy as np
import zmq

MAGIC = 0x524D4246  # the bytes "FBMR"
VERSION = 2
TOPICS = {1: "frame", 2: "mr", 3: "end", 4: "checkpoint"}
HEADER = struct.Struct("<IHHQdQIIIIdd")  # 64 bytes, docs/stream.md "Header"
TOTALS = struct.Struct("<QQQII")         # 32 bytes, docs/stream.md "End totals"
FIELD_POSITION, FIELD_VELOCITY, FIELD_RADIUS = 1, 2, 4


class ProtocolError(Exception):
    pass


def decode(parts):
    """One multipart message -> (topic, header dict, arrays dict or end totals)."""
    if len(parts) < 2 or len(parts[1]) != HEADER.size:
        raise ProtocolError(f"malformed message: {len(parts)} part(s)")
    (magic, version, topic, sequence, time_s, count, fields, window, sample, samples_per_window,
     window_start_s, sample_interval_s) = HEADER.unpack(parts[1])
    if magic != MAGIC:
        raise ProtocolError("not a fluidbed-mr message (bad magic)")
    if version != VERSION:
        raise ProtocolError(f"message format version {version}, this subscriber reads {VERSION}")
    name = TOPICS.get(topic)
    if name is None or parts[0].decode() != name:
        raise ProtocolError(f"topic '{parts[0].decode()}' does not match header topic {topic}")
    header = dict(topic=name, sequence=sequence, time_s=time_s, particle_count=count, fields=fields,
                  window_index=window, sample_index=sample, samples_per_window=samples_per_window,
                  window_start_s=window_start_s, sample_interval_s=sample_interval_s)
    where = f"{name} message #{sequence}"
    if name == "end":
        if len(parts) != 4 or len(parts[2]) != TOTALS.size:
            raise ProtocolError(f"{where}: malformed end message")
        frames, mr_samples, mr_windows, status, _ = TOTALS.unpack(parts[2])
        return name, header, dict(frames=frames, mr_samples=mr_samples, mr_windows=mr_windows,
                                  status=status, reason=parts[3].decode())
    if fields & ~(FIELD_POSITION | FIELD_VELOCITY | FIELD_RADIUS):
        raise ProtocolError(f"{where}: unknown field bits {fields}")
    present = [(bit, label, width) for bit, label, width in
               ((FIELD_POSITION, "position", 3), (FIELD_VELOCITY, "velocity", 3), (FIELD_RADIUS, "radius", 1))
               if fields & bit]
    if len(parts) != 2 + len(present):
        raise ProtocolError(f"{where}: has {len(parts)} parts, header announces {2 + len(present)}")
    arrays = {}
    for part, (_, label, width) in zip(parts[2:], present):
        if len(part) != 8 * width * count:
            raise ProtocolError(f"{where}: {label} part has {len(part)} bytes, expected {8 * width * count}")
        values = np.frombuffer(part, dtype="<f8")
        arrays[label] = values.reshape(count, 3) if width == 3 else values
    if name == "mr" and not sample < samples_per_window:
        raise ProtocolError(f"{where}: sample index {sample} outside a window of {samples_per_window}")
    return name, header, arrays


def receive(endpoint, topics, timeout_s):
    context = zmq.Context()
    socket = context.socket(zmq.SUB)
    socket.setsockopt(zmq.LINGER, 0)
    socket.connect(endpoint)
    for topic in topics + ["end"]:  # `end` last: the publisher's --wait counts it
        socket.setsockopt_string(zmq.SUBSCRIBE, topic)
    print(f"subscriber: subscribed to {', '.join(topics + ['end'])} on {endpoint}", file=sys.stderr, flush=True)
    expected = {t: 0 for t in TOPICS.values()}
    windows = 0
    last_frame = None
    particles = None
    try:
        while True:
            if not socket.poll(int(timeout_s * 1000)):
                raise ProtocolError(f"no message for {timeout_s:g} s after {expected['frame']} frame and "
                                    f"{expected['mr']} mr messages")
            name, header, body = decode(socket.recv_multipart())
            if header["sequence"] != expected[name]:
                late = " (joined late? start the publisher with --wait N)" if expected[name] == 0 else ""
                raise ProtocolError(f"{name} message #{header['sequence']}: gap, expected #{expected[name]}{late}")
            expected[name] += 1
            if name == "end":
                return check_end(body, topics, expected, windows), last_frame, particles
            particles = header["particle_count"]
            if name == "mr" and header["sample_index"] + 1 == header["samples_per_window"]:
                windows += 1
            if name == "frame":
                last_frame = (header["time_s"], body)
    finally:
        socket.close()
        context.term()


def check_end(totals, topics, received, windows):
    if totals["status"] != 0:
        raise ProtocolError(f"publisher aborted: {totals['reason']}")
    if "frame" in topics and totals["frames"] != received["frame"]:
        raise ProtocolError(f"end reports {totals['frames']} frames, received {received['frame']}")
    if "mr" in topics and (totals["mr_samples"], totals["mr_windows"]) != (received["mr"], windows):
        raise ProtocolError(f"end reports {totals['mr_samples']} mr samples in {totals['mr_windows']} windows, "
                            f"received {received['mr']} in {windows}")
    return dict(frames=received["frame"], mr_samples=received["mr"], mr_windows=windows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("endpoint", help="tcp://host:port or ipc:///path of simulate --publish")
    parser.add_argument("--topics", default="frame", help="comma-separated: frame, mr (default: frame)")
    parser.add_argument("--timeout-s", type=float, default=60.0, help="longest silence, s (default: 60)")
    args = parser.parse_args()
    topics = [t for t in args.topics.split(",") if t]
    if not topics or any(t not in ("frame", "mr") for t in topics):
        parser.error(f"--topics {args.topics}: choose from frame, mr")
    try:
        counts, last_frame, particles = receive(args.endpoint, topics, args.timeout_s)
    except ProtocolError as e:
        print(f"subscriber: error: {args.endpoint}: {e}", file=sys.stderr)
        return 4
    line = (f"subscriber: complete: {counts['frames']} frames, {counts['mr_samples']} mr samples in "
            f"{counts['mr_windows']} windows, {particles} particles")
    if last_frame is not None:
        time_s, arrays = last_frame
        line += f"; last frame t = {time_s:.6g} s, mean v_z = {arrays['velocity'][:, 2].mean():.6g} m/s"
    print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
