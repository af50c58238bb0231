#!/usr/bin/env python3
"""Bounded loopback check against a running `prefpush serve` (issue 9, item 11): N sockets send
one header line every 2 s for 16 s while /api/v1/health is timed (5 s timeout) every 2 s.

    python3 tests/bench/slow_header_clients.py PORT [N=70]
"""
import socket
import sys
import time
import urllib.request

port = int(sys.argv[1])
n = int(sys.argv[2]) if len(sys.argv) > 2 else 70
socks = []
for _ in range(n):
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(b"GET /api/v1/health HTTP/1.1\r\n")
    socks.append(s)
results = []
end = time.time() + 16
line = 0
while time.time() < end:
    for s in socks:
        try:
            s.sendall(b"X-Slow-%d: 1\r\n" % line)
        except OSError:
            pass  # cut by the server
    t = time.time()
    try:
        urllib.request.urlopen("http://127.0.0.1:%d/api/v1/health" % port, timeout=5).read()
        results.append("%.0f ms" % ((time.time() - t) * 1000))
    except Exception:
        results.append("failed after %.1f s" % (time.time() - t))
    line += 1
    time.sleep(max(0.0, 2 - (time.time() - t)))
for s in socks:
    s.close()
print("health while %d slow sockets: %s" % (n, ", ".join(results)))
