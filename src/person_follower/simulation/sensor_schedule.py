"""When the simulated sensors fire: on physics ticks, every `period_ticks` of them.

The simulator (node and lockstep runner) integrates at a fixed physics rate and
publishes each sensor on a tick, so a sensor's rate must be the physics rate divided
by a whole number. Rounding a rate that is not (30 Hz on 50 Hz physics is 1.67
ticks) would silently deliver another rate (25 Hz), so such a rate is refused.
"""

# Relative slack for rates written with a few decimals (16.667 Hz for 50 Hz / 3).
_RATIO_SLACK = 1e-3


def period_ticks(physics_rate_hz, rate_hz, name='rate_hz'):
    """Physics ticks between two frames of a sensor at ``rate_hz`` (0: the sensor is off, 0).

    Raises ValueError naming ``name`` when the rate is above the physics rate or does not
    divide it by a whole number.
    """
    if rate_hz <= 0:
        return 0
    ratio = physics_rate_hz / rate_hz
    ticks = int(round(ratio))
    if ticks < 1 or abs(ratio - ticks) > _RATIO_SLACK * ratio:
        choices = ', '.join('%g' % (physics_rate_hz / n) for n in range(1, 6))
        raise ValueError('%s = %g must be the physics rate %g Hz divided by a whole number (the sensors '
                         'fire on physics ticks), e.g. %s' % (name, rate_hz, physics_rate_hz, choices))
    return ticks
