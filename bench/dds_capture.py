"""A tshark capture of one DDS domain's ports on loopback, for the bench
drivers: start() returns once tshark says it is capturing; stop() ends it."""
import signal
import subprocess
import time


def start(pcap, domain):
    first = 7400 + 250 * domain  # the RTPS port range of the domain
    capture = subprocess.Popen(["tshark", "-q", "-B", "512", "-i", "lo", "-f", "udp portrange %d-%d" % (first, first + 249),
                                "-w", pcap], stderr=subprocess.PIPE, text=True)
    for line in capture.stderr:
        if "Capturing on" in line:
            break
    time.sleep(1)
    return capture


def stop(capture):
    time.sleep(2)  # the last datagrams
    capture.send_signal(signal.SIGINT)
    capture.communicate()
