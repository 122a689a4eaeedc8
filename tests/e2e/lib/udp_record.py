"""Records UDP datagrams for a test: `udp_record.py PORT OUT [SECONDS]` writes each
datagram as one line of hex to OUT (flushed as they come) until killed or SECONDS pass.
Standard library only."""
import socket
import sys
import time

port, path = int(sys.argv[1]), sys.argv[2]
seconds = float(sys.argv[3]) if len(sys.argv) > 3 else 3600.0
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
s.bind(("127.0.0.1", port))
s.settimeout(0.2)
end = time.monotonic() + seconds
with open(path, "w") as out:
    while time.monotonic() < end:
        try:
            data = s.recv(65536)
        except socket.timeout:
            continue
        out.write(data.hex() + "\n")
        out.flush()
