#!/usr/bin/python3
"""What DDS-Security costs: the same active run, plain and secure, side by
side in one invocation (alternating, --repeats times each), over UDP on
loopback under one tshark capture per run of the run's own DDS ports.

Per arm, the mean over its runs of:
  AP@0.5 / AP@0.7   from summary.json (secure must equal plain)
  accounted/f       bytes per frame the BandwidthMeters counted (the
                    project's topics: payload + RTPS overhead estimate; blind
                    to security, by design)
  wire/f            IP bytes per frame of every captured packet: discovery,
                    handshakes, heartbeats and the encrypted payloads included
  p50 / p99 ms      the ego's frame latency
  CPU s             user + system time of every process of the run
Prints the table (markdown) and writes it with the raw runs to OUT.

  /usr/bin/python3 bench/security_overhead.py build runs/security --cars 5 --frames 20 --repeats 2
(root, tshark, openssl)
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

import dds_capture

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "lib"))
import runs  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def wire_bytes(pcap):
    out = subprocess.run(["tshark", "-r", pcap, "-T", "fields", "-e", "ip.len"], capture_output=True, text=True, check=True).stdout
    return sum(int(x.split(",")[0]) for x in out.split() if x)


def one_run(a, arm, index, certs):
    out = os.path.join(a.out, "%s_%d" % (arm, index))
    domain = a.domain + index * 2 + (arm == "secure")
    pcap = out + ".pcapng"
    os.makedirs(a.out, exist_ok=True)
    command = [os.path.join(a.build, "sim_harness", "actformer_launch"), "--transport", "udp", "--domain", str(domain),
               "--cars", str(a.cars), "--frames", str(a.frames), "--modes", "active", "--out", out]
    if arm == "secure":
        command += ["--security", certs]
    capture = dds_capture.start(pcap, domain)
    try:
        with open(out + ".log", "w") as log:
            child = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
            _, status, usage = os.wait4(child.pid, 0)
    finally:
        dds_capture.stop(capture)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("%s run %d failed; see %s.log" % (arm, index, out))
    summary = runs.summary(out, a.cars)
    frames = summary["frames"]
    return {
        "arm": arm, "ap50": summary["ap50"], "ap70": summary["ap70"], "frames": frames,
        "frames_complete": summary["frames_complete"],
        "accounted_per_frame": summary["bytes_per_frame"]["total"],
        "wire_per_frame": wire_bytes(pcap) / frames,
        "p50_ms": summary["latency_ms"]["p50"], "p99_ms": summary["latency_ms"]["p99"],
        # ru of the launcher's waited-for descendants: every process of the run
        "cpu_s": usage.ru_utime + usage.ru_stime,
    }


def table(runs):
    rows = ["| arm | runs | AP@0.5 | AP@0.7 | accounted/f | wire/f | p50 ms | p99 ms | CPU s |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    means = {}
    for arm in ("plain", "secure"):
        mine = [r for r in runs if r["arm"] == arm]
        m = {k: statistics.mean(r[k] for r in mine) for k in mine[0] if k != "arm"}
        means[arm] = m
        rows.append("| %s | %d | %.3f | %.3f | %.2f MB | %.2f MB | %.1f | %.1f | %.1f |" % (
            arm, len(mine), m["ap50"], m["ap70"], m["accounted_per_frame"] / 1e6, m["wire_per_frame"] / 1e6,
            m["p50_ms"], m["p99_ms"], m["cpu_s"]))
    p, s = means["plain"], means["secure"]
    rows.append("| secure / plain | | | | %.3f | %.3f | %.2f | %.2f | %.2f |" % (
        s["accounted_per_frame"] / p["accounted_per_frame"], s["wire_per_frame"] / p["wire_per_frame"],
        s["p50_ms"] / p["p50_ms"], s["p99_ms"] / p["p99_ms"], s["cpu_s"] / p["cpu_s"]))
    return "\n".join(rows) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("out")
    parser.add_argument("--cars", type=int, default=5)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--domain", type=int, default=160)
    a = parser.parse_args()
    certs = os.path.join(os.path.abspath(a.out), "certs")
    subprocess.run([os.path.join(ROOT, "scripts", "make-certs"), certs, "--agents", str(a.cars - 1)], check=True)
    runs = []
    for index in range(a.repeats):
        for arm in ("plain", "secure"):
            runs.append(one_run(a, arm, index, certs))
            print("%s %d: %s" % (arm, index, json.dumps(runs[-1])), flush=True)
    text = table(runs)
    print(text)
    with open(os.path.join(a.out, "security_overhead.md"), "w") as f:
        f.write(text)
    with open(os.path.join(a.out, "security_overhead.json"), "w") as f:
        json.dump(runs, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
