"""Provoke one failure of HexaPlatform.fmu through FMPy and report what the host saw as JSON.

Usage: python failures.py FMU CASE, with CASE one of nan, bad_parameter, refused_parameter,
back_in_time. Exits 0 if the host process survived (a crash would give a signal exit code).
"""

import json
import math
import os
import sys

from fmpy.fmi1 import FMICallException

from hexamodel.fmi.host import FmuSession


def step(session, t, statuses):
    try:
        session.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3)
        statuses.append(0)
    except FMICallException as error:
        statuses.append(int(error.status))


def main(fmu, case):
    start = {"actuator.max_length": 1.7} if case == "bad_parameter" else {}
    session = FmuSession(fmu, start)
    statuses = []
    pose = session.refs(["pose.x", "pose.y", "pose.z", "pose.roll", "pose.pitch", "pose.yaw"])
    step(session, 0.0, statuses)
    if case == "nan":
        session.fmu.setReal([pose[4]], [math.nan])
        step(session, 0.001, statuses)
        session.fmu.setReal([pose[4]], [0.0])
        step(session, 0.001, statuses)  # the refused step again, with a good input
    elif case == "refused_parameter":
        session.fmu.setReal(session.refs(["payload.mass"]), [900.0])
        step(session, 0.001, statuses)
        statuses.append(session.fmu.getReal(session.refs(["payload.mass"]))[0])
    elif case == "back_in_time":
        step(session, 0.001, statuses)
        step(session, 0.0005, statuses)  # not where the last step ended: refused
    forces = session.fmu.getReal(session.refs([f"leg.force[{i}]" for i in range(1, 7)]))
    session.close()
    print(json.dumps({"statuses": statuses, "messages": [m[2] for m in session.messages],
                      "message_status": [m[0] for m in session.messages], "forces": forces}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])  # closes the session: the instance is freed
    # As docs/fmu.md tells users of pythonfmu FMUs: leave without the interpreter's exit
    # (pythonfmu 0.7 reads freed memory there).
    sys.stdout.flush()
    os._exit(0)
