"""What the KlvBridge rostests share: waiting for the bridge to have opened its stream."""
import time

OPENINGS = "openings (the stream ended or fell silent: opened again)"


def wait_for_the_bridge(case, openings=1):
    """Until the bridge's diagnostics (case.diag, guarded by case.lock) count @p openings
    openings of its stream, then a second for libavformat to bind the port: a fixed wait
    is too short on a loaded machine, and datagrams sent before the bind are lost."""
    deadline = time.time() + 60.0
    while time.time() < deadline:
        with case.lock:
            if int(case.diag.get(OPENINGS, "0")) >= openings:
                break
        time.sleep(0.1)
    with case.lock:
        case.assertGreaterEqual(int(case.diag.get(OPENINGS, "0")), openings, f"the bridge's diagnostics: {case.diag}")
    time.sleep(1.0)
