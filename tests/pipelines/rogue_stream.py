#!/usr/bin/env python3
"""Peers that break the stream's rules (docs/stream.md), for the stream tests.

  rogue_stream.py double-subscribe EP OUT      one XSUB connection sends "\\x01end" twice, then
                                               counts what it receives until end or SIGTERM
  rogue_stream.py double-subscribe-silent EP OUT
                                               the same with the study's keys from $KEYS (CURVE),
                                               after a second connection, which never subscribes,
                                               has completed its handshake
  rogue_stream.py subscriber EP KIND OUT       a SUB to frame and end, KIND plain (no CURVE) or
                                               foreign (CURVE with the publisher's public key from
                                               $KEYS but a key pair of its own); counts until SIGTERM
  rogue_stream.py big-part EP BYTES -- CMD...  an XPUB that runs CMD (a subscriber of EP), waits
                                               for its subscription to end, sends a frame whose
                                               position part is BYTES long, and prints
                                               "exit=RC maxrss_kb=KB" for CMD
  rogue_stream.py frame EP COUNT KIND -- CMD    the same, but the frame's header claims COUNT
                                               particles; KIND nan: COUNT particles with every
                                               field, particle 1 at z = NaN; KIND short: one
                                               particle's positions only (24 bytes)

OUT receives one line: "messages=N first=TOPIC#SEQ" (first=none when nothing arrived).
"""
import os
import signal
import struct
import subprocess
import sys

import zmq
import zmq.utils.monitor


def count_until_stopped(sock, out_path):
    stopped = []
    signal.signal(signal.SIGTERM, lambda *_: stopped.append(True))
    messages, first = 0, "none"
    with open(out_path, "w") as out:
        out.write("ready\n")
    while not stopped:
        if not sock.poll(100):
            continue
        parts = sock.recv_multipart()
        topic = parts[0].decode(errors="replace")
        if messages == 0 and len(parts) > 1 and len(parts[1]) == 64:
            first = f"{topic}#{struct.unpack('<IHHQ', parts[1][:16])[3]}"
        messages += 1
        if topic == "end":
            break
    with open(out_path, "w") as out:
        out.write(f"messages={messages} first={first}\n")


def use_study_keys(sock):
    keys = os.environ["KEYS"]

    def key(name):
        with open(os.path.join(keys, name)) as f:
            return f.read().strip().encode()

    sock.curve_serverkey = key("publisher.public")
    sock.curve_publickey = key("subscriber.public")
    sock.curve_secretkey = key("subscriber.secret")


def silent_connection(endpoint):
    """A SUB connection with the study's keys that never subscribes; returns once it is admitted."""
    sock = zmq.Context.instance().socket(zmq.SUB)
    use_study_keys(sock)
    monitor = sock.get_monitor_socket(zmq.EVENT_HANDSHAKE_SUCCEEDED)
    sock.connect(endpoint)
    zmq.utils.monitor.recv_monitor_message(monitor)
    return sock


def double_subscribe(endpoint, out_path, curve=False):
    sock = zmq.Context.instance().socket(zmq.XSUB)
    if curve:
        use_study_keys(sock)
    sock.connect(endpoint)
    sock.send(b"\x01frame")
    sock.send(b"\x01end")
    sock.send(b"\x01end")
    count_until_stopped(sock, out_path)


def subscriber(endpoint, kind, out_path):
    sock = zmq.Context.instance().socket(zmq.SUB)
    if kind == "foreign":
        with open(os.path.join(os.environ["KEYS"], "publisher.public")) as f:
            sock.curve_serverkey = f.read().strip().encode()
        sock.curve_publickey, sock.curve_secretkey = zmq.curve_keypair()
    sock.connect(endpoint)
    sock.setsockopt(zmq.SUBSCRIBE, b"frame")
    sock.setsockopt(zmq.SUBSCRIBE, b"end")
    count_until_stopped(sock, out_path)


def serve_one_frame(endpoint, make_parts, command):
    """Binds an XPUB, runs CMD, sends it one frame once it subscribes to end; prints its exit.

    make_parts() builds the frame's parts after CMD has started, so that CMD's peak memory never
    counts a large part that this process held when it forked."""
    sock = zmq.Context.instance().socket(zmq.XPUB)
    sock.setsockopt(zmq.LINGER, 0)
    sock.bind(endpoint)
    child = subprocess.Popen(command)
    while True:
        if sock.poll(100) and sock.recv() == b"\x01end":
            break
        if child.poll() is not None:
            break
    if child.poll() is None:
        sock.send_multipart([b"frame"] + make_parts(), copy=False)
    _, status, usage = os.wait4(child.pid, 0)
    print(f"exit={os.waitstatus_to_exitcode(status)} maxrss_kb={usage.ru_maxrss}")


def frame_header(count, fields):
    return struct.pack("<IHHQdQIIIIdd", 0x524D4246, 2, 1, 0, 0.0, count, fields, 0, 0, 0, 0.0, 0.0)


def big_part(endpoint, size, command):
    serve_one_frame(endpoint, lambda: [frame_header(size // 24, 7), bytearray(size)], command)


def hostile_frame(endpoint, count, kind, command):
    if kind == "short":
        parts = [frame_header(count, 1), struct.pack("<3d", 0.0, 0.0, 0.01)]
    else:
        position = [0.0, 0.0, 0.01] * count
        position[3 * 1 + 2] = float("nan")
        parts = [frame_header(count, 7), struct.pack(f"<{3 * count}d", *position),
                 struct.pack(f"<{3 * count}d", *([0.0] * (3 * count))),
                 struct.pack(f"<{count}d", *([6e-4] * count))]
    serve_one_frame(endpoint, lambda: parts, command)


def main():
    mode = sys.argv[1]
    if mode == "double-subscribe":
        double_subscribe(sys.argv[2], sys.argv[3])
    elif mode == "double-subscribe-silent":
        silent = silent_connection(sys.argv[2])
        double_subscribe(sys.argv[2], sys.argv[3], curve=True)
        silent.close(linger=0)
    elif mode == "subscriber":
        subscriber(sys.argv[2], sys.argv[3], sys.argv[4])
    elif mode == "frame":
        assert sys.argv[5] == "--"
        hostile_frame(sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[6:])
    elif mode == "big-part":
        assert sys.argv[4] == "--"
        big_part(sys.argv[2], int(sys.argv[3]), sys.argv[5:])
    else:
        sys.exit(f"rogue_stream.py: unknown mode {mode}")


if __name__ == "__main__":
    main()
