#!/usr/bin/env python3
"""A projectile with quadratic air drag, as a gdmi plant worker (docs/plant-protocol.md).

Actions: angle (launch angle, degrees) and speed (launch speed, m/s), launched from the
ground at height 0. Outcomes: range (the horizontal distance where it comes back to
height 0, m) and apex (its maximum height, m).

Physics: gravity G and drag acceleration -K |v| v, integrated with fixed-step RK4 of step
DT until the height falls below 0; the landing point is interpolated linearly between
the last two steps. Plain Python, standard library only; deterministic, so an action
always gives the same outcome to the last bit.
"""

import json
import math
import os
import sys

G = 9.81  # gravity, m/s^2
K = 0.02  # drag coefficient, 1/m: drag acceleration = -K |v| v
DT = 0.002  # RK4 step, s
T_MAX = 120.0  # a flight longer than this is an error, s

FINGERPRINT = "projectile g=%r k=%r dt=%r rk4" % (G, K, DT)


def derivative(vx, vy):
    """The acceleration (ax, ay) at velocity (vx, vy)."""
    drag = K * math.sqrt(vx * vx + vy * vy)
    return -drag * vx, -G - drag * vy


def fly(angle_deg, speed):
    """Returns (range, apex) of a launch at angle_deg degrees and speed m/s."""
    theta = math.radians(angle_deg)
    x, y = 0.0, 0.0
    vx, vy = speed * math.cos(theta), speed * math.sin(theta)
    apex = 0.0
    h = DT
    steps = int(T_MAX / DT)
    for _ in range(steps):
        # RK4 on (x, y, vx, vy); the position's derivative is the velocity.
        a1x, a1y = derivative(vx, vy)
        v2x, v2y = vx + 0.5 * h * a1x, vy + 0.5 * h * a1y
        a2x, a2y = derivative(v2x, v2y)
        v3x, v3y = vx + 0.5 * h * a2x, vy + 0.5 * h * a2y
        a3x, a3y = derivative(v3x, v3y)
        v4x, v4y = vx + h * a3x, vy + h * a3y
        a4x, a4y = derivative(v4x, v4y)
        nx = x + h / 6.0 * (vx + 2.0 * v2x + 2.0 * v3x + v4x)
        ny = y + h / 6.0 * (vy + 2.0 * v2y + 2.0 * v3y + v4y)
        vx += h / 6.0 * (a1x + 2.0 * a2x + 2.0 * a3x + a4x)
        vy += h / 6.0 * (a1y + 2.0 * a2y + 2.0 * a3y + a4y)
        if ny < 0.0:
            # Landed between this step and the last: interpolate to height 0.
            return x + (nx - x) * y / (y - ny), apex
        x, y = nx, ny
        if y > apex:
            apex = y
    raise ValueError("still flying after %g s" % T_MAX)


def run(request):
    """The reply to one request (a parsed JSON object)."""
    rid = request.get("id") if isinstance(request, dict) else None
    try:
        if not isinstance(request, dict) or "execute" not in request:
            raise ValueError("expected an object with `id` and `execute`")
        action = request["execute"]
        if not isinstance(action, list) or len(action) != 2:
            raise ValueError("expected 2 actions (angle, speed), got %s" % json.dumps(action))
        if not all(isinstance(a, (int, float)) and not isinstance(a, bool) for a in action):
            raise ValueError("the actions must be numbers, got %s" % json.dumps(action))
        angle, speed = float(action[0]), float(action[1])
        if not (math.isfinite(angle) and math.isfinite(speed)):
            raise ValueError("the actions must be finite, got %s" % json.dumps(action))
        if not 0.0 < angle < 180.0 or speed <= 0.0:
            raise ValueError("expected 0 < angle < 180 degrees and speed > 0 m/s, got %s"
                             % json.dumps(action))
        distance, apex = fly(angle, speed)
        return {"id": rid, "outcome": [distance, apex]}
    except (ValueError, OverflowError) as e:
        return {"id": rid, "error": str(e)}


def main():
    requests = os.fdopen(int(os.environ.get("GDMI_PLANT_REQUESTS", "3")), "r")
    replies = os.fdopen(int(os.environ.get("GDMI_PLANT_REPLIES", "4")), "w")

    def send(message):
        replies.write(json.dumps(message) + "\n")
        replies.flush()

    send({
        "protocol": 1,
        "name": "projectile with drag",
        "actions": ["angle", "speed"],
        "outcomes": ["range", "apex"],
        "fingerprint": FINGERPRINT,
    })
    for line in requests:
        if not line.strip():
            continue
        try:
            request = json.loads(line)
        except ValueError as e:
            send({"id": None, "error": "a request that is not JSON: %s" % e})
            continue
        send(run(request))
    return 0


if __name__ == "__main__":
    sys.exit(main())
