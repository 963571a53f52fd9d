"""A stranger at a learner's sockets, for the fault tests (Debian's python3-zmq; the
Envelopes are encoded by hand, as proto/messages.proto lays them out, so that no protobuf
module is needed).

  peer.py KEYS ENDPOINT noise              random, empty, multi-part and cut frames (PUSH)
  peer.py KEYS ENDPOINT hello ID N PERIOD  N Hellos of worker ID, one each PERIOD s (PUSH)
  peer.py KEYS ENDPOINT big MIB N          N Envelopes of MIB MiB of fragments (PUSH)
  peer.py KEYS ENDPOINT listen SECONDS     prints how many messages the weights socket sent (SUB)

KEYS is a keys folder (copo keygen's layout: worker.key, worker.pub, learner.pub) for a
CURVE client, or - for none. TRIAL (hello) gives the obs_dim and scenario in the Hello.
"""
import os
import sys
import time

import zmq

SCHEMA = 4  # proto/messages.proto Schema.CURRENT


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def field(number, payload):  # a length-delimited field
    return varint(number << 3 | 2) + varint(len(payload)) + payload


def number(field_number, n):  # a varint field
    return varint(field_number << 3) + varint(n)


def envelope(body_field, body):
    return number(1, SCHEMA) + field(body_field, body)


def key(path):
    with open(path, "rb") as f:
        return [l.strip() for l in f if l.strip() and not l.startswith(b"#")][0]


def socket(kind, keys, endpoint):
    s = zmq.Context.instance().socket(kind)
    s.setsockopt(zmq.LINGER, 1000)
    s.setsockopt(zmq.SNDTIMEO, 1000)  # a PUSH with no peer that let it in blocks otherwise
    if keys != "-":
        s.curve_secretkey = key(os.path.join(keys, "worker.key"))
        s.curve_publickey = key(os.path.join(keys, "worker.pub"))
        s.curve_serverkey = key(os.path.join(keys, "learner.pub"))
    s.connect(endpoint)
    return s


def send(s, frame, **kw):
    try:
        s.send(frame, **kw)
    except zmq.Again:
        pass  # not let in: nothing goes


def main():
    keys, endpoint, action = sys.argv[1:4]
    args = sys.argv[4:]
    if action == "listen":
        s = socket(zmq.SUB, keys, endpoint)
        s.setsockopt(zmq.SUBSCRIBE, b"")
        got, end = 0, time.time() + float(args[0])
        while time.time() < end:
            if s.poll(100):
                s.recv()
                got += 1
        print(got)
        zmq.Context.instance().destroy(linger=0)
        return
    s = socket(zmq.PUSH, keys, endpoint)
    time.sleep(0.3)  # the handshake
    if action == "noise":
        for i in range(50):
            send(s, os.urandom(1 + i * 37))
        send(s, b"")
        s.send_multipart([b"a", b"b"])
        send(s, b"\x08\x03\x52\x05\x0a\x03abc")  # another schema version
    elif action == "hello":
        worker, count, period, obs_dim, scenario = args[0], int(args[1]), float(args[2]), int(args[3]), args[4]
        hello = (field(1, b"worker") + field(2, worker.encode()) + number(3, os.getpid())
                 + number(4, obs_dim) + number(5, 0) + field(6, scenario.encode()))
        for _ in range(count):
            send(s, envelope(12, hello))
            time.sleep(period)
    elif action == "big":
        mib, count = float(args[0]), int(args[1])
        floats = os.urandom(int(mib * (1 << 20)) // 4 * 4)
        body = number(3, 96) + number(4, 2) + field(10, floats)
        frame = envelope(10, body)
        for _ in range(count):
            send(s, frame, copy=False)
            time.sleep(0.2)
    time.sleep(0.5)
    # A peer the learner never let in still has its messages queued: drop them.
    zmq.Context.instance().destroy(linger=0)


main()
