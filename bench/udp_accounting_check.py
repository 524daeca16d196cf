#!/usr/bin/python3
"""Checks the project's byte accounting against a packet capture over UDP
(shared memory off). Runs the launcher (active mode by default) with
--transport udp under tshark on the run's own DDS ports, then compares:

  accounted: the sum over every process of the bytes its BandwidthMeter
             counted as received (payload + RTPS overhead estimate), for the
             project's topics: what reached each reader once;
  captured:  the IP length of every captured packet carrying DATA or
             DATA_FRAG from a user (non-builtin) writer: what crossed the wire.

Discovery, heartbeats and acknowledgements are neither accounted nor
counted as captured. Prints both and their ratio; exits 1 if they differ by
more than 5%.

  /usr/bin/python3 bench/udp_accounting_check.py build runs/udp_check --cars 3 --frames 10
"""
import argparse
import glob
import json
import os
import subprocess
import sys

import dds_capture


def accounted_bytes(folder):
    total = 0
    per_topic = {}
    for path in glob.glob(os.path.join(folder, "**", "*.traffic.json"), recursive=True):
        with open(path) as f:
            report = json.load(f)
        for e in report["totals"]:
            if e["direction"] != "received":
                continue
            b = e["payload_bytes"] + e["overhead_bytes"]
            total += b
            topic = e["topic"].split(".")[0]
            per_topic[topic] = per_topic.get(topic, 0) + b
    return total, per_topic


def captured_bytes(pcap):
    # One line per packet: IP length, submessage ids, writer entity kinds.
    out = subprocess.run(["tshark", "-r", pcap, "-Y", "rtps", "-T", "fields", "-E", "separator=/t",
                          "-e", "ip.len", "-e", "rtps.sm.id", "-e", "rtps.sm.wrEntityId.entityKind"],
                         capture_output=True, text=True, check=True).stdout
    total = packets = 0
    for line in out.splitlines():
        fields = line.split("\t")
        if len(fields) < 3 or not fields[0]:
            continue
        ids = [int(x, 0) for x in fields[1].split(",") if x]
        kinds = [int(x, 0) for x in fields[2].split(",") if x]
        carries_data = any(i in (0x15, 0x16) for i in ids)
        user_writer = any(k in (0x02, 0x03) for k in kinds)  # user writer with / without key
        if carries_data and user_writer:
            total += int(fields[0].split(",")[0])
            packets += 1
    return total, packets


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("out")
    parser.add_argument("--cars", default="3")
    parser.add_argument("--frames", default="10")
    parser.add_argument("--modes", default="active")
    parser.add_argument("--domain", type=int, default=77)
    a = parser.parse_args()
    os.makedirs(a.out, exist_ok=True)
    pcap = os.path.join(a.out, "capture.pcapng")
    capture = dds_capture.start(pcap, a.domain)
    try:
        subprocess.run([os.path.join(a.build, "sim_harness", "actformer_launch"), "--transport", "udp", "--domain", str(a.domain),
                        "--cars", a.cars, "--frames", a.frames, "--modes", a.modes, "--out", a.out], check=True)
    finally:
        dds_capture.stop(capture)
    accounted, per_topic = accounted_bytes(a.out)
    captured, packets = captured_bytes(pcap)
    ratio = accounted / captured if captured else float("nan")
    print("accounted (sum of received, payload + overhead estimate): %d bytes" % accounted)
    for topic, b in sorted(per_topic.items()):
        print("  %-16s %12d" % (topic, b))
    print("captured (IP length of user DATA/DATA_FRAG packets):      %d bytes in %d packets" % (captured, packets))
    print("accounted / captured = %.4f" % ratio)
    return 0 if abs(ratio - 1) <= 0.05 else 1


if __name__ == "__main__":
    sys.exit(main())
