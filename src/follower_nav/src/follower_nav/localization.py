"""An AMCL-like particle filter for a 2D laser on a known map, without rospy.

The models are amcl's (Probabilistic Robotics, ch. 5 and 6):

- motion: ``sample_motion_model_odometry`` for a differential drive, the odometry
  step split into rotation, translation, rotation with noise from alpha1..alpha4
  (alpha1: rotation from rotation, alpha2: rotation from translation, alpha3:
  translation from translation, alpha4: translation from rotation);
- sensor: the likelihood field, ``pz = z_hit exp(-d^2 / (2 sigma_hit^2)) + z_rand / range_max``
  for a beam end point at distance ``d`` from the nearest occupied cell, and the
  particle weight multiplied by ``1 + sum(pz^3)`` as amcl does;
- the filter updates only after the odometry moved ``update_min_d`` or turned
  ``update_min_a``, resamples every ``resample_interval`` updates with low-variance
  (systematic) resampling, and with KLD sampling keeps as many particles as the
  number of occupied histogram bins needs (Fox 2003), within [min, max];
- the estimate is the weighted mean and covariance of the heaviest cluster of
  connected histogram bins.
"""
import math
import statistics
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from follower_nav.geometry import wrap_angle
from follower_nav.ros_params import Bounds, OneOf, check_fields, parameter, read_dataclass


def compose(a, b):
    """Pose a (+) b for (x, y, yaw) tuples (b expressed in a's frame)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], float(wrap_angle(a[2] + b[2])))


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-(c * a[0] + s * a[1]), -(-s * a[0] + c * a[1]), float(wrap_angle(-a[2])))


def map_to_odom(map_to_base, odom_to_base):
    """The map -> odom transform that makes map -> odom -> base_link equal ``map_to_base``."""
    return compose(map_to_base, inverse(odom_to_base))


LASER_MODELS = ('likelihood_field', 'likelihood_field_prob')
POSITIVE = Bounds(0.0, low_open=True)
NON_NEGATIVE = Bounds(0.0)
UNIT = Bounds(0.0, 1.0)
OPEN_UNIT = Bounds(0.0, 1.0, low_open=True, high_open=True)


@dataclass
class LocalizationParams:
    min_particles: int = parameter(500, '-', Bounds(1), doc_range='[1, max_particles]')
    max_particles: int = parameter(2000, '-', doc_range='>= min_particles')
    kld_err: float = parameter(0.01, '-', OPEN_UNIT)
    kld_z: float = parameter(0.99, '-', OPEN_UNIT)
    odom_alpha1: float = parameter(0.02, '-', NON_NEGATIVE)
    odom_alpha2: float = parameter(0.02, '-', NON_NEGATIVE)
    odom_alpha3: float = parameter(0.02, '-', NON_NEGATIVE)
    odom_alpha4: float = parameter(0.02, '-', NON_NEGATIVE)
    update_min_d: float = parameter(0.2, 'm', NON_NEGATIVE)
    update_min_a: float = parameter(0.2, 'rad', NON_NEGATIVE)
    resample_interval: int = parameter(2, '-', Bounds(1))
    laser_model_type: str = parameter('likelihood_field', '-', OneOf(LASER_MODELS))   # amcl's default first
    laser_max_beams: int = parameter(120, '-', Bounds(2))
    laser_z_hit: float = parameter(0.95, '-', UNIT)
    laser_z_rand: float = parameter(0.05, '-', UNIT)
    laser_sigma_hit: float = parameter(0.2, 'm', POSITIVE)
    laser_likelihood_max_dist: float = parameter(2.0, 'm', POSITIVE)
    laser_min_range: float = parameter(-1.0, 'm')      # <= 0: the scan's own range_min
    laser_max_range: float = parameter(-1.0, 'm')      # <= 0: the scan's own range_max
    recovery_alpha_slow: float = parameter(0.0, '-', UNIT)   # 0: no random particles injected
    recovery_alpha_fast: float = parameter(0.0, '-', UNIT)
    bin_size_xy_m: float = parameter(0.5, 'm', POSITIVE)         # KLD / clustering histogram
    bin_size_yaw_rad: float = parameter(math.radians(10.0), 'rad', POSITIVE)

    def validate(self):
        """Each field's rule (ros_params.check_fields), then what spans fields."""
        check_fields(self)
        if not self.min_particles <= self.max_particles:
            raise ValueError('~min_particles = %r must be <= max_particles = %r'
                             % (self.min_particles, self.max_particles))
        if not self.laser_z_hit + self.laser_z_rand > 0:
            raise ValueError('~laser_z_hit and ~laser_z_rand must not both be 0')


class ParticleFilter:
    """Particles (N, 3) with weights (N,) on an OccupancyMap; see the module docstring."""

    def __init__(self, occupancy_map, params=None, rng=None):
        self.params = params if params is not None else LocalizationParams()
        self.params.validate()
        self.map = occupancy_map
        self.rng = rng if rng is not None else np.random.default_rng()
        occupied = occupancy_map.occupied_mask()
        if occupied.any():
            distance = ndimage.distance_transform_edt(~occupied) * occupancy_map.resolution
        else:
            distance = np.full(occupied.shape, np.inf)
        self._field_m = np.minimum(distance, self.params.laser_likelihood_max_dist).astype(np.float32)
        free = np.argwhere(occupancy_map.free_mask())          # (k, 2) as (iy, ix)
        self._free_cells = free[:, ::-1]
        self.particles = np.zeros((0, 3))
        self.weights = np.zeros(0)
        self._last_odom = None
        self._updates = 0
        self._force_update = False
        self._w_slow = self._w_fast = 0.0
        self.pose = None
        self.covariance = np.zeros((3, 3))
        self.initialized = False

    # -- initialisation ---------------------------------------------------------------
    def set_initial_pose(self, pose, covariance):
        """Gaussian particles around ``pose`` (x, y, yaw) with 3x3 ``covariance``
        (x, y, yaw), as amcl does on /initialpose."""
        cov = np.asarray(covariance, dtype=float).reshape(3, 3)
        cov = 0.5 * (cov + cov.T) + 1e-12 * np.eye(3)
        n = self.params.max_particles
        samples = self.rng.multivariate_normal(np.asarray(pose, dtype=float), cov, size=n)
        samples[:, 2] = wrap_angle(samples[:, 2])
        self._reset(samples)

    def global_localization(self):
        """Particles spread uniformly over the free space (amcl's global_localization)."""
        n = self.params.max_particles
        if len(self._free_cells) == 0:
            raise ValueError('the map has no free cell')
        cells = self._free_cells[self.rng.integers(0, len(self._free_cells), n)]
        xy = self.map.cell_to_world(cells) + self.rng.uniform(-0.5, 0.5, (n, 2)) * self.map.resolution
        yaw = self.rng.uniform(-math.pi, math.pi, n)
        self._reset(np.column_stack([xy, yaw]))

    def restart_motion_from(self, odom_pose):
        """Take ``odom_pose`` as the odometry at which the current particles hold: the
        next update moves them by the odometry from there (an initial pose stamped in
        the past is carried forward to the scan's time this way, as amcl does)."""
        self._last_odom = None if odom_pose is None else tuple(float(v) for v in odom_pose)
        self._force_update = True

    def _reset(self, particles):
        self.particles = particles
        self.weights = np.full(len(particles), 1.0 / len(particles))
        self._force_update = True
        self._w_slow = self._w_fast = 0.0
        self.initialized = True
        self._estimate()

    # -- filter step ------------------------------------------------------------------
    def update(self, odom_pose, ranges, angles, laser_pose_in_base=(0.0, 0.0, 0.0),
               range_min=0.0, range_max=math.inf):
        """Filter one scan taken at odometry pose ``odom_pose`` (x, y, yaw in odom).

        ``ranges``/``angles`` are the beams in the laser frame; returns True when the
        filter was updated (motion large enough, or first scan after an initial pose).
        """
        if not self.initialized:
            return False
        odom_pose = tuple(float(v) for v in odom_pose)
        if self._last_odom is None:
            self._last_odom = odom_pose
            self._force_update = True
        p = self.params
        delta = _odom_delta(self._last_odom, odom_pose)
        moved = (abs(delta[0]) > p.update_min_d or abs(delta[1]) > p.update_min_d
                 or abs(delta[2]) > p.update_min_a)
        if not (moved or self._force_update):
            return False
        if any(d != 0.0 for d in delta):   # a forced update moves the particles too, as amcl
            self.apply_motion(self._last_odom, odom_pose)
        self._last_odom = odom_pose
        self._force_update = False
        self.apply_scan(ranges, angles, laser_pose_in_base, range_min, range_max)
        self._updates += 1
        if self._updates % p.resample_interval == 0:
            self.resample()
        self._estimate()
        return True

    def apply_motion(self, old_odom, new_odom):
        """sample_motion_model_odometry for every particle."""
        p = self.params
        dx, dy = new_odom[0] - old_odom[0], new_odom[1] - old_odom[1]
        trans = math.hypot(dx, dy)
        rot1 = float(wrap_angle(math.atan2(dy, dx) - old_odom[2])) if trans >= 0.01 else 0.0
        rot2 = float(wrap_angle(new_odom[2] - old_odom[2] - rot1))
        # Driving backwards is a rotation of ~pi: its noise is that of the small angle.
        rot1_noise = min(abs(rot1), abs(float(wrap_angle(rot1 - math.pi))))
        rot2_noise = min(abs(rot2), abs(float(wrap_angle(rot2 - math.pi))))
        n = len(self.particles)
        normal = self.rng.standard_normal((n, 3))
        a1, a2, a3, a4 = p.odom_alpha1, p.odom_alpha2, p.odom_alpha3, p.odom_alpha4
        rot1_hat = rot1 - normal[:, 0] * math.sqrt(a1 * rot1_noise ** 2 + a2 * trans ** 2)
        trans_sd = math.sqrt(a3 * trans ** 2 + a4 * (rot1_noise ** 2 + rot2_noise ** 2))
        trans_hat = trans - normal[:, 1] * trans_sd
        rot2_hat = rot2 - normal[:, 2] * math.sqrt(a1 * rot2_noise ** 2 + a2 * trans ** 2)
        yaw = self.particles[:, 2]
        self.particles[:, 0] += trans_hat * np.cos(yaw + rot1_hat)
        self.particles[:, 1] += trans_hat * np.sin(yaw + rot1_hat)
        self.particles[:, 2] = wrap_angle(yaw + rot1_hat + rot2_hat)

    def apply_scan(self, ranges, angles, laser_pose_in_base=(0.0, 0.0, 0.0), range_min=0.0,
                   range_max=math.inf):
        """Weight the particles with the likelihood field model."""
        p = self.params
        ranges = np.asarray(ranges, dtype=float).ravel()
        angles = np.asarray(angles, dtype=float).ravel()
        r_min = p.laser_min_range if p.laser_min_range > 0 else range_min
        r_max = p.laser_max_range if p.laser_max_range > 0 else range_max
        if not math.isfinite(r_max):
            r_max = float(np.nanmax(ranges[np.isfinite(ranges)])) if np.isfinite(ranges).any() else 1.0
        step = max(1.0, (len(ranges) - 1) / (p.laser_max_beams - 1))
        index = np.unique(np.round(np.arange(0, len(ranges), step)).astype(int).clip(0, len(ranges) - 1))
        r, a = ranges[index], angles[index]
        use = np.isfinite(r) & (r < r_max) & (r >= r_min)
        r, a = r[use], a[use]
        if len(r) == 0:
            return
        pz_field, pz_outside = self._pz_field(r_max)
        lx, ly, lyaw = laser_pose_in_base
        x, y, yaw = self.particles[:, 0:1], self.particles[:, 1:2], self.particles[:, 2:3]
        c, s = np.cos(yaw), np.sin(yaw)
        # Beam end points in grid coordinates (cells), in float32; the beam directions
        # by angle addition, so only N + B sines and cosines are evaluated, not N x B.
        m = self.map
        mc, ms = math.cos(m.origin_yaw), math.sin(m.origin_yaw)
        sensor_x = x + c * lx - s * ly - m.origin_x
        sensor_y = y + s * lx + c * ly - m.origin_y
        sensor_gx = ((mc * sensor_x + ms * sensor_y) / m.resolution).astype(np.float32)
        sensor_gy = ((-ms * sensor_x + mc * sensor_y) / m.resolution).astype(np.float32)
        heading_c = (c * mc + s * ms).astype(np.float32)        # particle heading in the grid frame
        heading_s = (s * mc - c * ms).astype(np.float32)
        beam_c = (np.cos(lyaw + a) * r / m.resolution).astype(np.float32)[None, :]
        beam_s = (np.sin(lyaw + a) * r / m.resolution).astype(np.float32)[None, :]
        ix = np.floor(sensor_gx + heading_c * beam_c - heading_s * beam_s).astype(np.int32)
        iy = np.floor(sensor_gy + heading_s * beam_c + heading_c * beam_s).astype(np.int32)
        inside = (ix >= 0) & (ix < m.width) & (iy >= 0) & (iy < m.height)
        pz = pz_field[np.where(inside, iy * m.width + ix, 0)]
        pz[~inside] = pz_outside
        if p.laser_model_type == 'likelihood_field':
            log_likelihood = np.log1p(np.sum(pz ** 3, axis=1))
        else:
            log_likelihood = np.sum(np.log(pz), axis=1)
        # Weights in log space with the best particle at exp(0) = 1, so that 60 beam
        # probabilities multiplied together cannot underflow.
        offset = float(log_likelihood.max())
        weights = self.weights * np.exp(log_likelihood - offset)
        total = weights.sum()
        if not (total > 0 and np.isfinite(total)):
            self.weights = np.full(len(weights), 1.0 / len(weights))
            return
        total_unscaled = total * math.exp(min(offset, 700.0))
        w_avg = total_unscaled / len(weights)      # the previous weights summed to 1
        if p.recovery_alpha_slow > 0:
            # amcl's short- and long-term averages of the measurement likelihood.
            if self._w_slow == 0:
                self._w_slow = self._w_fast = w_avg
            else:
                self._w_slow += p.recovery_alpha_slow * (w_avg - self._w_slow)
                self._w_fast += p.recovery_alpha_fast * (w_avg - self._w_fast)
        self.weights = weights / total

    def _pz_field(self, r_max):
        """Per-cell beam probability ``z_hit exp(-d^2 / 2 sigma^2) + z_rand / r_max`` (flat
        float32), cached per range_max, and its value off the map (d = max distance)."""
        if getattr(self, '_pz_key', None) != r_max:
            p = self.params
            d = self._field_m.ravel().astype(np.float64)
            field = p.laser_z_hit * np.exp(-(d * d) / (2.0 * p.laser_sigma_hit ** 2)) + p.laser_z_rand / r_max
            d_out = p.laser_likelihood_max_dist
            outside = p.laser_z_hit * math.exp(-(d_out * d_out) / (2.0 * p.laser_sigma_hit ** 2)) + \
                p.laser_z_rand / r_max
            self._pz_cache = (field.astype(np.float32), np.float32(outside))
            self._pz_key = r_max
        return self._pz_cache

    def resample(self):
        """Low-variance resampling; the count follows the KLD bound when min < max."""
        p = self.params
        n_max = p.max_particles
        random_probability = 0.0
        if p.recovery_alpha_slow > 0 and self._w_slow > 0:
            random_probability = max(0.0, 1.0 - self._w_fast / self._w_slow)
        cumulative = np.cumsum(self.weights)
        cumulative[-1] = 1.0
        u = (self.rng.uniform() + np.arange(n_max)) / n_max
        drawn = self.particles[np.searchsorted(cumulative, u)]
        if random_probability > 0 and len(self._free_cells):
            replace = self.rng.uniform(size=n_max) < random_probability
            k = int(replace.sum())
            cells = self._free_cells[self.rng.integers(0, len(self._free_cells), k)]
            drawn[replace, :2] = self.map.cell_to_world(cells)
            drawn[replace, 2] = self.rng.uniform(-math.pi, math.pi, k)
        if p.min_particles < p.max_particles:
            drawn = drawn[self.rng.permutation(n_max)]     # bins are discovered in random order
            keys = self._bin_keys(drawn)
            _, first = np.unique(keys, axis=0, return_index=True)
            is_new = np.zeros(n_max, dtype=bool)
            is_new[first] = True
            bins_so_far = np.cumsum(is_new)
            needed = np.maximum(kld_sample_count(bins_so_far, p.kld_err, p.kld_z), p.min_particles)
            enough = np.nonzero(np.arange(1, n_max + 1) >= needed)[0]
            count = int(enough[0]) + 1 if len(enough) else n_max
            drawn = drawn[:count]
        self.particles = drawn.copy()
        self.weights = np.full(len(drawn), 1.0 / len(drawn))

    # -- estimate ---------------------------------------------------------------------
    def _bin_keys(self, particles):
        p = self.params
        return np.column_stack([np.floor(particles[:, 0] / p.bin_size_xy_m),
                                np.floor(particles[:, 1] / p.bin_size_xy_m),
                                np.floor((particles[:, 2] + math.pi) / p.bin_size_yaw_rad)]).astype(np.int64)

    def _estimate(self):
        """Mean and covariance of the heaviest cluster of 26-connected histogram bins."""
        keys = self._bin_keys(self.particles)
        low = keys.min(axis=0)
        shape = keys.max(axis=0) - low + 1
        members = np.arange(len(self.particles))
        if np.prod(shape) <= 2_000_000:
            grid = np.zeros(shape, dtype=bool)
            k = keys - low
            grid[k[:, 0], k[:, 1], k[:, 2]] = True
            labels, count = ndimage.label(grid, structure=np.ones((3, 3, 3), dtype=bool))
            particle_label = labels[k[:, 0], k[:, 1], k[:, 2]]
            cluster_weight = np.bincount(particle_label, weights=self.weights, minlength=count + 1)
            members = np.nonzero(particle_label == int(np.argmax(cluster_weight)))[0]
        w = self.weights[members]
        w = w / w.sum()
        pts = self.particles[members]
        mean_yaw = math.atan2(float(np.sum(w * np.sin(pts[:, 2]))), float(np.sum(w * np.cos(pts[:, 2]))))
        mean = np.array([np.sum(w * pts[:, 0]), np.sum(w * pts[:, 1]), mean_yaw])
        diff = pts - mean
        diff[:, 2] = wrap_angle(diff[:, 2])
        self.pose = tuple(float(v) for v in mean)
        self.covariance = (diff * w[:, None]).T @ diff

    @property
    def particle_count(self):
        return len(self.particles)


class Localizer:
    """What nodes/localizer and the lockstep runner run: a ParticleFilter fed the
    odometry and the scans, answering map -> odom and the time to stamp it with.

    map -> odom is post-dated ``transform_tolerance_s`` past the scan it was computed
    from, as amcl does, or past the time it was filtered when that is later (a filter
    that lags under load): tf then interpolates, instead of refusing to extrapolate, a
    lookup at the time of the next scan or of a camera image taken before that scan
    is filtered. That holds while the tolerance exceeds the scan period plus the
    filter's latency; ``update`` counts the scans that arrive later than the stamp
    already published (``uncovered_scans``), which would make such lookups fail.

        localizer = Localizer(occupancy_map, LocalizationParams(), transform_tolerance_s=0.3)
        localizer.set_initial_pose((x, y, yaw), covariance, odom_at_stamp)
        for map_to_odom, stamp_s in localizer.update(scan_stamp_s, odom_pose, ranges, angles, ...):
            publish(map_to_odom, stamp_s)
    """

    def __init__(self, occupancy_map, params=None, transform_tolerance_s=0.3, rng=None, startup_backdate_s=0.0):
        if not transform_tolerance_s >= 0.0:
            raise ValueError('transform_tolerance_s must be >= 0')
        if not startup_backdate_s >= 0.0:
            raise ValueError('startup_backdate_s must be >= 0')
        self.filter = ParticleFilter(occupancy_map, params, rng)
        self.transform_tolerance_s = float(transform_tolerance_s)
        self.startup_backdate_s = float(startup_backdate_s)
        self.map_to_odom = None         # (x, y, yaw), the latest estimate
        self.stamp_s = -math.inf        # the latest stamp handed out for it
        self.last_scan_s = None
        self.uncovered_scans = 0        # scans newer than the map -> odom already published
        self.filter_updated = False     # whether the last update() ran the filter (a new estimate)

    @property
    def initialized(self):
        return self.filter.initialized

    def set_map(self, occupancy_map):
        """A new map: the filter restarts around the current estimate (if any)."""
        old = self.filter
        self.filter = ParticleFilter(occupancy_map, old.params, old.rng)
        if old.initialized:
            self.filter.set_initial_pose(old.pose, old.covariance)
            self.filter.restart_motion_from(old._last_odom)

    def set_initial_pose(self, pose, covariance, odom_at_stamp=None):
        """Particles around ``pose`` (x, y, yaw in map), which the robot held when its
        odometry read ``odom_at_stamp`` (odom -> base_link at the pose's stamp); the
        next scan carries it forward by the odometry since then. Without
        ``odom_at_stamp`` the pose holds at the next scan."""
        self.filter.set_initial_pose(pose, covariance)
        self.filter.restart_motion_from(odom_at_stamp)
        if odom_at_stamp is not None:
            self.map_to_odom = map_to_odom(tuple(float(v) for v in pose), odom_at_stamp)

    def global_localization(self):
        self.filter.global_localization()
        self.filter.restart_motion_from(self.filter._last_odom)

    def pose_of(self, odom_pose):
        """map -> base_link for an odometry pose, through the latest map -> odom (None before)."""
        return None if self.map_to_odom is None else compose(self.map_to_odom, odom_pose)

    def update(self, scan_stamp_s, odom_pose, ranges, angles, laser_pose_in_base=(0.0, 0.0, 0.0),
               range_min=0.0, range_max=math.inf, now_s=None):
        """Filter the scan taken at ``scan_stamp_s`` (odometry ``odom_pose`` then), at
        clock time ``now_s`` (default: the scan's stamp, as in lockstep).

        Returns the transforms to publish, [(map_to_odom, stamp_s), ...] with strictly
        increasing stamps: none before the filter has a pose or for a scan older than
        the last; the first one also at the scan's own time, so that lookups at that
        scan's time find data to interpolate, and before that ``startup_backdate_s``
        earlier (no earlier than 1 ns): a robot starting up stands at its initial pose,
        and the images and scans taken while the stack started then transform instead
        of extrapolating into the past.
        """
        self.filter_updated = False
        if not self.filter.initialized:
            return []
        scan_stamp_s = float(scan_stamp_s)
        if self.last_scan_s is not None and scan_stamp_s <= self.last_scan_s:
            return []
        if scan_stamp_s > self.stamp_s and math.isfinite(self.stamp_s):
            self.uncovered_scans += 1
        self.last_scan_s = scan_stamp_s
        updated = self.filter.update(odom_pose, ranges, angles, laser_pose_in_base, range_min, range_max)
        self.filter_updated = updated
        if updated or self.map_to_odom is None:
            self.map_to_odom = map_to_odom(self.filter.pose, odom_pose)
        out = []
        if not math.isfinite(self.stamp_s):
            earliest_s = max(1e-9, scan_stamp_s - self.startup_backdate_s)
            if self.startup_backdate_s > 0.0 and earliest_s < scan_stamp_s:
                out.append((self.map_to_odom, earliest_s))
            out.append((self.map_to_odom, scan_stamp_s))
        stamp_s = max(scan_stamp_s, scan_stamp_s if now_s is None else float(now_s)) + self.transform_tolerance_s
        if stamp_s > (out[-1][1] if out else self.stamp_s):
            out.append((self.map_to_odom, stamp_s))
        if out:
            self.stamp_s = out[-1][1]
        return out


def _odom_delta(old, new):
    """Odometry change (dx, dy in odom, dyaw) as amcl compares it with the thresholds."""
    return new[0] - old[0], new[1] - old[1], float(wrap_angle(new[2] - old[2]))


def kld_sample_count(k_bins, err, z_quantile):
    """Fox's KLD bound: particles needed for ``k_bins`` occupied bins (array-friendly).

    n = (k - 1) / (2 err) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3, with
    z the upper ``z_quantile`` standard normal quantile.
    """
    # The stdlib's quantile: importing scipy.stats here cost the node a 1-3 s stall at its
    # first resampling (the robot's first 0.4 m), during which map -> odom was not published.
    z = statistics.NormalDist().inv_cdf(z_quantile)
    k = np.asarray(k_bins, dtype=float)
    km1 = np.maximum(k - 1.0, 1e-9)
    b = 2.0 / (9.0 * km1)
    n = km1 / (2.0 * err) * (1.0 - b + np.sqrt(b) * z) ** 3
    return np.where(k <= 1, 1, np.ceil(n)).astype(int)


@dataclass(frozen=True)
class LocalizerStartParams:
    """What the localizer reads beside the filter's LocalizationParams and the runner reads too:
    how far map -> odom is post-dated, and the spread of the start (initial_pose_* is the node's)."""
    transform_tolerance: float = parameter(0.3, 's', Bounds(0.0))
    initial_cov_xx: float = parameter(0.25, 'm^2', Bounds(0.0))
    initial_cov_yy: float = parameter(0.25, 'm^2', Bounds(0.0))
    initial_cov_aa: float = parameter((math.pi / 12) ** 2, 'rad^2', Bounds(0.0))

    def covariance(self):
        return np.diag([self.initial_cov_xx, self.initial_cov_yy, self.initial_cov_aa])


def read_localizer_params(get):
    """(LocalizationParams, transform tolerance s, initial covariance 3 x 3) from a rospy.get_param-like
    ``get``: what nodes/localizer and the lockstep runner's ``pf`` localizer read of config/localizer.yaml
    for the filter, its stamps and its start. Raises ros_params.ParamError naming a bad one."""
    params = read_dataclass(LocalizationParams, get, '~')
    start = read_dataclass(LocalizerStartParams, get, '~')
    return params, start.transform_tolerance, start.covariance()
