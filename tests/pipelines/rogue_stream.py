#!/usr/bin/env python3
"""Peers that break the stream's rules (docs/stream.md), for the stream tests.

  rogue_stream.py double-subscribe EP OUT      one XSUB connection sends "\\x01end" twice, then
                                               counts what it receives until end or SIGTERM
  rogue_stream.py subscriber EP KIND OUT       a SUB to frame and end, KIND plain (no CURVE) or
                                               foreign (CURVE with the publisher's public key from
                                               $KEYS but a key pair of its own); counts until SIGTERM
  rogue_stream.py big-part EP BYTES -- CMD...  an XPUB that runs CMD (a subscriber of EP), waits
                                               for its subscription to end, sends a frame whose
                                               position part is BYTES long, and prints
                                               "exit=RC maxrss_kb=KB" for CMD

OUT receives one line: "messages=N first=TOPIC#SEQ" (first=none when nothing arrived).
"""
import os
import signal
import struct
import subprocess
import sys

import zmq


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


def double_subscribe(endpoint, out_path):
    sock = zmq.Context.instance().socket(zmq.XSUB)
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


def big_part(endpoint, size, command):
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
        header = struct.pack("<IHHQdQIIIIdd", 0x524D4246, 2, 1, 0, 0.0, size // 24, 7, 0, 0, 0, 0.0, 0.0)
        sock.send_multipart([b"frame", header, bytearray(size)], copy=False)
    _, status, usage = os.wait4(child.pid, 0)
    print(f"exit={os.waitstatus_to_exitcode(status)} maxrss_kb={usage.ru_maxrss}")


def main():
    mode = sys.argv[1]
    if mode == "double-subscribe":
        double_subscribe(sys.argv[2], sys.argv[3])
    elif mode == "subscriber":
        subscriber(sys.argv[2], sys.argv[3], sys.argv[4])
    elif mode == "big-part":
        assert sys.argv[4] == "--"
        big_part(sys.argv[2], int(sys.argv[3]), sys.argv[5:])
    else:
        sys.exit(f"rogue_stream.py: unknown mode {mode}")


if __name__ == "__main__":
    main()
