#!/usr/bin/env python3
"""The systemd side of a vehicle service, without systemd: this test plays the service manager.

It binds the notification socket systemd would (NOTIFY_SOCKET), starts tp-control and tp-motor-io
on the system clock with WATCHDOG_USEC as a unit with WatchdogSec would, and checks that each
says READY=1, then pings WATCHDOG=1 from its loop at about a quarter of the interval; that the
pings stop while the process is stopped (SIGSTOP: what a hung loop looks like to systemd) and
come back after SIGCONT; and STOPPING=1 on SIGTERM.
"""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

WATCHDOG_USEC = 2_000_000  # as the units (WatchdogSec=2s): pings expected every 0.5 s


def collect(sock, seconds):
    """Datagrams received within `seconds`, with their arrival times (monotonic)."""
    out = []
    until = time.monotonic() + seconds
    while True:
        left = until - time.monotonic()
        if left <= 0:
            return out
        sock.settimeout(left)
        try:
            data = sock.recv(4096)
        except socket.timeout:
            return out
        out.append((time.monotonic(), data.decode(errors="replace")))


def check_service(binary, args, src, failures):
    name = os.path.basename(binary)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "notify")
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        sock.bind(path)
        env = dict(os.environ, NOTIFY_SOCKET=path, WATCHDOG_USEC=str(WATCHDOG_USEC))
        env.pop("WATCHDOG_PID", None)
        domain = str(200 + os.getpid() % 20)
        cmd = [binary, "--clock", "system", "--domain", domain, "--profile",
               os.path.join(src, "deploy/dds/trackpilot.xml"), "--config",
               os.path.join(src, "deploy/config/sim.yaml")] + args
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            first = collect(sock, 5.0)
            texts = [t for _, t in first]
            if not any("READY=1" in t for t in texts):
                failures.append(f"{name}: no READY=1 within 5 s (got {texts[:3]})")
            pings = [at for at, t in first if "WATCHDOG=1" in t]
            if len(pings) < 8:
                failures.append(f"{name}: {len(pings)} WATCHDOG=1 pings in 5 s, want >= 8")
            gaps = [b - a for a, b in zip(pings, pings[1:])]
            worst = max(gaps) if gaps else float("inf")
            if worst > WATCHDOG_USEC * 1e-6 / 2:
                failures.append(f"{name}: a gap of {worst:.3f} s between pings "
                                f"(watchdog {WATCHDOG_USEC * 1e-6} s)")
            proc.send_signal(signal.SIGSTOP)
            time.sleep(0.05)
            collect(sock, 0.05)  # what was sent before the stop took effect
            stopped = [t for _, t in collect(sock, 1.5) if "WATCHDOG=1" in t]
            if stopped:
                failures.append(f"{name}: {len(stopped)} pings while stopped")
            proc.send_signal(signal.SIGCONT)
            resumed = [t for _, t in collect(sock, 1.5) if "WATCHDOG=1" in t]
            if len(resumed) < 2:
                failures.append(f"{name}: {len(resumed)} pings in 1.5 s after SIGCONT, want >= 2")
            proc.send_signal(signal.SIGTERM)
            rc = proc.wait(timeout=15)
            last = [t for _, t in collect(sock, 0.5)]
            if not any("STOPPING=1" in t for t in last):
                failures.append(f"{name}: no STOPPING=1 on SIGTERM (got {last[-3:]})")
            if rc != 0:
                failures.append(f"{name}: exit code {rc} after SIGTERM: "
                                f"{proc.stderr.read().decode(errors='replace')[-400:]}")
            print(f"{name}: READY=1, {len(pings)} pings in 5 s (largest gap {worst:.3f} s), "
                  f"{len(stopped)} in 1.5 s stopped, {len(resumed)} in 1.5 s after SIGCONT, rc {rc}")
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            sock.close()


def main():
    bindir, src = sys.argv[1], sys.argv[2]
    failures = []
    check_service(os.path.join(bindir, "tp-control"), [], src, failures)
    check_service(os.path.join(bindir, "tp-motor-io"), [], src, failures)
    for f in failures:
        print("FAIL:", f)
    print(f"{0 if failures else 1} passed, {1 if failures else 0} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
