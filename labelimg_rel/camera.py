"""Camera model: a 3x4 projection from robot base coordinates to pixels (numpy only, no Qt).

The manipulator's known 3D position says where the robot is in the image better than its box, but
only once we know how base coordinates map to pixels. The map is estimated by DLT from clicks
(end-effector position <-> the pixel where the end effector is seen), with Hartley normalisation,
a Least-Median-of-Squares search over 6-point samples so a few wrong clicks do not pull it, and
Levenberg-Marquardt refinement of the reprojection error. A known camera (ROS ``camera_info``
intrinsics plus a camera-from-base transform) can be loaded instead; reading and writing camera
files is ``camera_io.py`` (the documents themselves: ``formats/camera_file.py``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .pose_track import PoseTrack
from .sync import default_max_gap_ms, sync

FORMAT = "labelimg-rel-camera"
VERSION = 1
MIN_POINTS = 6
MAX_POINTS = 10_000  # clicks are made by hand; more is a wrong file, and the sampling is O(n)
MIN_ROBUST_POINTS = 8  # below this a 6-point sample leaves too little redundancy to judge clicks
SHAPE_RATIO = 0.02  # spread along the thinnest axis / the widest below which points are flat
RAYLEIGH_99 = 3.035  # 99 % quantile of the pixel error norm, in units of per-axis sigma
DISTORTION_MODELS = ("plumb_bob", "rational_polynomial", "equidistant")
EXTRINSIC_KEYS = ("T_camera_base", "camera_from_base")
INVERSE_EXTRINSIC_KEYS = ("T_base_camera", "base_from_camera")


class CalibrationError(ValueError):
    """Points that cannot give a camera (too few, degenerate, inconsistent); says why."""


@dataclass(eq=False)  # arrays inside: == would be ambiguous
class Camera:
    """``P`` maps homogeneous base coordinates to pixels; K/R/t/D are kept when they are known."""

    P: np.ndarray  # (3, 4); P[2] . [x y z 1] > 0 in front (fitted: = depth, |P[2, :3]| = 1)
    K: np.ndarray | None = None  # (3, 3) intrinsics
    R: np.ndarray | None = None  # (3, 3) camera-from-base rotation
    t: np.ndarray | None = None  # (3,) camera-from-base translation
    image_size: tuple[int, int] | None = None  # (width, height)
    source: str = ""
    D: np.ndarray | None = None  # distortion coefficients (applied by project when given)
    distortion_model: str | None = None

    def __post_init__(self) -> None:
        self.P = np.asarray(self.P, dtype=np.float64)
        if self.P.shape != (3, 4) or not np.isfinite(self.P).all():
            raise ValueError("P must be a finite 3x4 matrix")

    @classmethod
    def from_krt(cls, K: np.ndarray, R: np.ndarray, t: np.ndarray,
                 image_size: tuple[int, int] | None = None, source: str = "",
                 D: np.ndarray | None = None, distortion_model: str | None = None) -> Camera:
        K, R, t = (np.asarray(a, dtype=np.float64) for a in (K, R, t))
        return cls(K @ np.hstack([R, t.reshape(3, 1)]), K, R, t.reshape(3), image_size, source,
                   D, distortion_model)

    @property
    def center(self) -> np.ndarray:
        """The camera centre in base coordinates (where the GUI could draw the camera)."""
        return -np.linalg.solve(self.P[:, :3], self.P[:, 3])

    def project(self, xyz: np.ndarray) -> np.ndarray:
        """(N, 3) base coordinates -> (N, 2) pixels; NaN for points behind the camera."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return self._project(np.asarray(xyz, dtype=np.float64).reshape(-1, 3))

    def _project(self, X: np.ndarray) -> np.ndarray:
        K, R, t, D = self.K, self.R, self.t, self.D
        if D is None or not np.any(D) or K is None or R is None or t is None:
            h = X @ self.P[:, :3].T + self.P[:, 3]
            uv = h[:, :2] / h[:, 2:3]
            uv[h[:, 2] <= 0] = np.nan
            return uv
        c = X @ R.T + t
        x, y = c[:, 0] / c[:, 2], c[:, 1] / c[:, 2]
        xd, yd = _distort(x, y, D, self.distortion_model or "plumb_bob")
        uv = np.stack([xd, yd, np.ones_like(xd)], axis=1) @ K.T
        uv = uv[:, :2] / uv[:, 2:3]
        uv[c[:, 2] <= 0] = np.nan
        return uv


def _distort(x: np.ndarray, y: np.ndarray, D: np.ndarray, model: str
             ) -> tuple[np.ndarray, np.ndarray]:
    """OpenCV/ROS distortion of normalised image coordinates."""
    k = np.zeros(8)
    k[:min(len(D), 8)] = D[:8]
    r2 = x * x + y * y
    if model == "equidistant":
        r = np.sqrt(r2)
        th = np.arctan(r)
        th_d = th * (1 + k[0] * th**2 + k[1] * th**4 + k[2] * th**6 + k[3] * th**8)
        s = np.where(r > 1e-12, th_d / np.where(r > 1e-12, r, 1.0), 1.0)
        return x * s, y * s
    k1, k2, p1, p2, k3, k4, k5, k6 = k
    radial = (1 + k1 * r2 + k2 * r2**2 + k3 * r2**3) / (1 + k4 * r2 + k5 * r2**2 + k6 * r2**3)
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return xd, yd


@dataclass(eq=False)
class CalibrationResult:
    camera: Camera
    rms_px: float  # over the inliers
    residuals_px: np.ndarray  # (N,) reprojection error of every point, outliers included
    inliers: np.ndarray  # (N,) bool
    threshold_px: float | None = None  # the outlier threshold used (None: not robust)
    offset_ms: float = 0.0  # clock offset added to image times when the poses were taken

    @property
    def n_points(self) -> int:
        return len(self.residuals_px)

    @property
    def n_inliers(self) -> int:
        return int(self.inliers.sum())


def _as_points(xyz: np.ndarray, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    X = np.asarray(xyz, dtype=np.float64)
    x = np.asarray(uv, dtype=np.float64)
    if X.ndim != 2 or X.shape[1] != 3 or x.shape != (len(X), 2):
        raise CalibrationError(f"need (N, 3) positions and (N, 2) pixels, got {X.shape} and "
                               f"{x.shape}")
    if not (np.isfinite(X).all() and np.isfinite(x).all()):
        raise CalibrationError("positions and pixels must be finite numbers")
    return X, x


def check_points(xyz: np.ndarray, uv: np.ndarray) -> None:
    """Refuse point sets that cannot fix a 3x4 camera, with the reason a user can act on."""
    n = len(xyz)
    if n < MIN_POINTS:
        raise CalibrationError(f"{n} point(s); a camera needs at least {MIN_POINTS} clicks")
    if n > MAX_POINTS:
        raise CalibrationError(f"{n} points; more than {MAX_POINTS} clicks is not a hand-made "
                               "calibration")
    s = np.linalg.svd(xyz - xyz.mean(axis=0), compute_uv=False) / math.sqrt(n)
    if s[0] <= 1e-12:
        raise CalibrationError("all end-effector positions are the same")
    if s[1] < SHAPE_RATIO * s[0]:
        raise CalibrationError("the end-effector positions lie on one line; click frames where "
                               "the arm is spread over the workspace in all three directions")
    if s[2] < SHAPE_RATIO * s[0]:
        raise CalibrationError("the end-effector positions lie in one plane; a 3x4 camera needs "
                               "depth too: add frames with the arm above or below that plane")
    distinct = len(np.unique(np.round((xyz - xyz.mean(axis=0)) / s[0], 4), axis=0))
    if distinct < MIN_POINTS:
        raise CalibrationError(f"only {distinct} distinct end-effector positions; need "
                               f"{MIN_POINTS}")
    su = np.linalg.svd(uv - uv.mean(axis=0), compute_uv=False) / math.sqrt(n)
    if su[0] < 1.0:
        raise CalibrationError("all clicks are at the same pixel")
    if su[1] < 1e-3 * su[0]:
        raise CalibrationError("all clicks lie on one line in the image")


def _normaliser(pts: np.ndarray) -> np.ndarray:
    """Hartley: centroid to the origin, mean distance sqrt(dim); keeps the DLT well conditioned."""
    d = pts.shape[1]
    c = pts.mean(axis=0)
    scale = math.sqrt(d) / max(float(np.linalg.norm(pts - c, axis=1).mean()), 1e-300)
    T = np.eye(d + 1)
    T[:d, :d] *= scale
    T[:d, d] = -scale * c
    return T


def _homog(pts: np.ndarray) -> np.ndarray:
    return np.hstack([pts, np.ones((len(pts), 1))])


def _dlt_rows(Xh: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(2N, 12): two rows per point of the linear system A p = 0."""
    z = np.zeros_like(Xh)
    ru = np.hstack([Xh, z, -x[:, :1] * Xh])
    rv = np.hstack([z, Xh, -x[:, 1:2] * Xh])
    return np.stack([ru, rv], axis=1).reshape(-1, 12)


def _residuals(P: np.ndarray, Xh: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Distances between projected and observed points; P may be batched (S, 3, 4)."""
    h = Xh @ np.swapaxes(P, -1, -2)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.linalg.norm(h[..., :2] / h[..., 2:3] - x, axis=-1)
    return np.where(np.isfinite(r), r, np.inf)


def _refine(P: np.ndarray, Xh: np.ndarray, x: np.ndarray, iters: int = 50) -> np.ndarray:
    """Levenberg-Marquardt on the reprojection error over the 12 entries of P (norm kept 1)."""
    p = P.ravel() / np.linalg.norm(P)

    def resid(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h = Xh @ p.reshape(3, 4).T
        with np.errstate(divide="ignore", invalid="ignore"):
            return (h[:, :2] / h[:, 2:3] - x).ravel(), h

    r, h = resid(p)
    cost, lam = float(r @ r), 1e-3
    for _ in range(iters):
        w = 1.0 / h[:, 2:3]
        J = np.zeros((len(Xh), 2, 12))
        J[:, 0, 0:4] = Xh * w
        J[:, 1, 4:8] = Xh * w
        J[:, 0, 8:12] = -Xh * (h[:, 0:1] * w * w)
        J[:, 1, 8:12] = -Xh * (h[:, 1:2] * w * w)
        J = J.reshape(-1, 12)  # type: ignore[assignment]
        H, g = J.T @ J, J.T @ r
        while lam < 1e12:
            A = H + lam * np.diag(np.diag(H)) + 1e-12 * np.trace(H) * np.eye(12)
            try:
                p_new = p - np.linalg.solve(A, g)
            except np.linalg.LinAlgError:
                lam *= 10
                continue
            p_new /= np.linalg.norm(p_new)
            r_new, h_new = resid(p_new)
            c_new = float(r_new @ r_new)
            if np.isfinite(c_new) and c_new < cost:
                break
            lam *= 10
        else:
            break
        done = cost - c_new <= 1e-12 * cost
        p, r, h, cost, lam = p_new, r_new, h_new, c_new, max(lam * 0.1, 1e-12)
        if done:
            break
    return p.reshape(3, 4)


def _solve_dlt(A: np.ndarray) -> np.ndarray:
    """Null vectors of (batched) DLT systems as 3x4 matrices."""
    return np.linalg.svd(A)[2][..., -1, :].reshape(A.shape[:-2] + (3, 4))


def _lmeds(A: np.ndarray, Xh: np.ndarray, x: np.ndarray, max_samples: int, seed: int
           ) -> tuple[np.ndarray, float]:
    """The 6-point DLT whose h-th smallest error over all points is least (LMedS with Rousseeuw's
    h = (n + 6 + 1) // 2, so the 6 points a sample fits exactly cannot make the score); no
    threshold needed. Returns (P, the h-th error)."""
    n = len(Xh)
    if math.comb(n, MIN_POINTS) <= max_samples:
        idx = np.array(list(itertools.combinations(range(n), MIN_POINTS)))
    else:
        rng = np.random.default_rng(seed)
        if n <= 1000:
            idx = np.argsort(rng.random((max_samples, n)), axis=1)[:, :MIN_POINTS]
        else:
            idx = np.array([rng.choice(n, MIN_POINTS, replace=False)
                            for _ in range(max_samples)])
    rows = np.stack([2 * idx, 2 * idx + 1], axis=2).reshape(len(idx), -1)
    As = A[rows]  # eigh of A^T A: twice as fast as SVD, and these fits only rank samples
    Ps = np.linalg.eigh(np.swapaxes(As, 1, 2) @ As)[1][..., :, 0].reshape(-1, 3, 4)
    h = (n + MIN_POINTS + 1) // 2
    score = np.sort(_residuals(Ps, Xh, x), axis=1)[:, h - 1]
    best = int(np.argmin(score))
    return Ps[best], float(score[best])


def _fit_subset(A: np.ndarray, Xh: np.ndarray, x: np.ndarray, keep: np.ndarray,
                refine: bool) -> np.ndarray:
    rows = np.repeat(keep, 2)
    sv = np.linalg.svd(A[rows], compute_uv=False)
    if sv[-2] < 1e-9 * sv[0]:
        raise CalibrationError("the points do not determine a camera (too few distinct views)")
    P = _solve_dlt(A[rows])
    return _refine(P, Xh[keep], x[keep]) if refine else P


def _readmit(A: np.ndarray, Xh: np.ndarray, xn: np.ndarray, px: float, keep: np.ndarray,
             P: np.ndarray, r: np.ndarray, thr: float, refine: bool
             ) -> tuple[np.ndarray, np.ndarray]:
    """Take back, nearest first, each excluded click that one camera fits together with the
    inliers within the threshold: with few clicks a good one can lie far from a fit without it."""
    while True:
        for j in np.argsort(r):
            if keep[j]:
                continue
            trial = keep.copy()
            trial[j] = True
            try:
                Pt = _fit_subset(A, Xh, xn, trial, refine)
            except CalibrationError:
                continue
            rt = _residuals(Pt, Xh, xn) * px
            if (rt[trial] <= thr).all():
                keep, P, r = trial, Pt, rt
                break
        else:
            return P, keep


def fit_dlt(xyz: np.ndarray, uv: np.ndarray, *, robust: bool = True,
            threshold_px: float | None = None, min_threshold_px: float = 2.0,
            max_samples: int = 300, seed: int = 0, refine: bool = True) -> CalibrationResult:
    """Camera from >= 6 position <-> pixel pairs. ``robust`` flags wrong clicks (LMedS, then
    refits on the points within ``threshold_px``, or 3 sigma of the inliers but at least
    ``min_threshold_px``); it needs 8 points, fewer are all used. Raises CalibrationError."""
    X, x = _as_points(xyz, uv)
    check_points(X, x)
    T3, T2 = _normaliser(X), _normaliser(x)
    Xh, xn = _homog(X) @ T3.T, (_homog(x) @ T2.T)[:, :2]
    A = _dlt_rows(Xh, xn)
    n, px = len(X), 1.0 / T2[0, 0]  # normalised units -> pixels
    keep = np.ones(n, dtype=bool)
    thr = None
    if robust and n >= MIN_ROBUST_POINTS:
        P, score = _lmeds(A, Xh, xn, max_samples, seed)
        r = _residuals(P, Xh, xn) * px
        q = ((n + MIN_POINTS + 1) // 2) / (n + 1)  # Rayleigh quantile of the h-th error
        sigma = score * px / math.sqrt(-2 * math.log(1 - q))
        thr = threshold_px if threshold_px is not None else \
            max(min_threshold_px, RAYLEIGH_99 * sigma)
        keep = r <= thr
        for _ in range(3):  # refit; drop what the refit still puts beyond the threshold
            if keep.sum() < max(MIN_POINTS, (n + 1) // 2):
                raise CalibrationError(f"only {int(keep.sum())} of {n} clicks agree on one "
                                       f"camera (within {thr:.1f} px); check the clicks")
            check_points(X[keep], x[keep])
            P = _fit_subset(A, Xh, xn, keep, refine)
            r = _residuals(P, Xh, xn) * px
            if (r[keep] <= thr).all():
                break
            keep = keep & (r <= thr)
        P, keep = _readmit(A, Xh, xn, px, keep, P, r, thr, refine)
    else:
        P = _fit_subset(A, Xh, xn, keep, refine)
    P = np.linalg.solve(T2, P @ T3)
    P /= np.linalg.norm(P[2, :3])  # then P[2] . [x y z 1] is the depth in base units
    w = _homog(X) @ P[2]
    if np.count_nonzero(w[keep] < 0) * 2 > keep.sum():
        P = -P
        w = -w
    if (w[keep] <= 0).any():
        raise CalibrationError(f"the fitted camera puts {int((w[keep] <= 0).sum())} clicked "
                               "point(s) behind it; the points do not determine the camera")
    cam = Camera(P, source=f"dlt: {int(keep.sum())} of {n} points")
    krt = decompose(P)
    if krt is not None:
        cam.K, cam.R, cam.t = krt
    res = np.linalg.norm(cam.project(X) - x, axis=1)
    rms = math.sqrt(float(np.mean(res[keep] ** 2)))
    return CalibrationResult(cam, rms, res, keep, thr)


def decompose(P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """P = s K [R | t] with K upper triangular (K[2,2] = 1, positive focal lengths) and R a
    rotation; None when P has no such form (a mirrored or affine fit)."""
    M = P[:, :3]
    if np.linalg.det(M) <= 0:
        return None
    flip = np.eye(3)[::-1]
    Q, U = np.linalg.qr((flip @ M).T)
    K, R = flip @ U.T @ flip, flip @ Q.T
    D = np.diag(np.sign(np.diag(K)))
    K, R = K @ D, D @ R
    t = np.linalg.solve(K, P[:, 3])
    return K / K[2, 2], R, t


@dataclass
class OffsetResult:
    offset_ms: float  # add to image times (as ``poses check --offset-ms``)
    rms_px: float  # at that offset: over the inliers (given camera: the trimmed RMS)
    result: CalibrationResult | None  # the fit at that offset (None when a camera was given)
    used: np.ndarray  # (N,) bool: clicks with poses over the whole search window
    offsets_ms: np.ndarray  # every offset tried
    cost_px: np.ndarray  # trimmed RMS at each offset tried
    at_edge: bool  # the best offset is at the end of the search window: widen it


def covered(track: PoseTrack, stamps_ns: np.ndarray, lo_ms: float, hi_ms: float,
            max_gap_ms: float) -> np.ndarray:
    """Which image times have poses, without gaps over max_gap_ms, over [t+lo, t+hi]."""
    s = track.stamps_ns
    gap = np.int64(round(max_gap_ms * 1e6))
    out = np.zeros(len(stamps_ns), dtype=bool)
    for i, t in enumerate(np.asarray(stamps_ns, dtype=np.int64)):
        a = np.searchsorted(s, t + np.int64(round(lo_ms * 1e6)), "right") - 1
        b = np.searchsorted(s, t + np.int64(round(hi_ms * 1e6)), "left")
        out[i] = a >= 0 and b < len(s) and bool((np.diff(s[a:b + 1]) <= gap).all())
    return out


def estimate_offset(track: PoseTrack, image_stamps_ns: np.ndarray, uv: np.ndarray,
                    camera: Camera | None = None, search_ms: tuple[float, float] = (-500, 500),
                    step_ms: float | None = None, *, robust: bool = True,
                    max_gap_ms: float | None = None, threshold_px: float | None = None
                    ) -> OffsetResult:
    """The image-to-pose clock offset minimising reprojection error, coarse to fine. Without a
    camera one is fitted at every offset tried. The cost is the RMS of the best 80 % of the clicks
    (all when not robust), so a wrong click weighs the same at every offset. The track is
    interpolated by the one rule of ``sync`` (``max_gap_ms`` None: the track's default)."""
    lo, hi = (float(v) for v in search_ms)
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise CalibrationError(f"search window {lo:g}..{hi:g} ms is empty or not finite")
    if len(track) < 2:
        raise CalibrationError("the pose track has fewer than 2 poses; nothing to interpolate")
    stamps = np.asarray(image_stamps_ns, dtype=np.int64)
    uv = np.asarray(uv, dtype=np.float64)
    if max_gap_ms is None:
        max_gap_ms = default_max_gap_ms(track)
    used = covered(track, stamps, lo, hi, max_gap_ms)
    if used.sum() < MIN_POINTS:
        raise CalibrationError(f"only {int(used.sum())} click(s) have poses over the whole "
                               f"{lo:g}..{hi:g} ms search window; need {MIN_POINTS}")
    st, x = stamps[used], uv[used]
    keep_n = len(st) - (len(st) // 5 if robust else 0)
    tried: dict[tuple[float, bool], float] = {}

    def cost(off: float, refine: bool) -> float:
        off = round(off, 4)
        refine = refine and camera is None
        if (off, refine) not in tried:
            xyz = sync(st, track, max_gap_ms, off, True, max_gap_ms).xyz
            try:
                if camera is not None:
                    r = np.linalg.norm(camera.project(xyz) - x, axis=1)
                else:
                    r = fit_dlt(xyz, x, robust=robust, refine=refine, threshold_px=threshold_px,
                                max_samples=300 if refine else 100).residuals_px
            except CalibrationError:
                r = np.full(len(x), np.inf)
            r = np.sort(np.where(np.isfinite(r), r, 1e9))[:keep_n]
            tried[off, refine] = math.sqrt(float(np.mean(r ** 2)))
        return tried[off, refine]

    if step_ms is None:
        step_ms = float(np.clip(np.median(np.diff(track.stamps_ns)) / 1e6, 1.0, 20.0))
    step_ms = max(float(step_ms), (hi - lo) / 2000)  # at most ~2000 coarse fits
    coarse = step_ms
    grid = np.arange(lo, hi + step_ms / 2, step_ms)
    costs = [cost(o, False) for o in grid]
    best = float(grid[int(np.argmin(costs))])
    finite = np.array([c for c in costs if c < 1e8])
    if len(finite) == 0 or finite.max() - finite.min() < max(0.05, 0.05 * finite.min()):
        raise CalibrationError("the reprojection error hardly changes with the clock offset (the "
                               "end effector barely moves at the clicked frames)")
    for level in (1, 2):
        step_ms /= 10
        fine = np.clip(best + np.arange(-10, 11) * step_ms, lo, hi)
        best = min(fine, key=lambda o: cost(float(o), level == 2))
    best = round(float(best), 4)
    xyz = sync(st, track, max_gap_ms, best, True, max_gap_ms).xyz
    result = None
    if camera is None:
        result = fit_dlt(xyz, x, robust=robust, threshold_px=threshold_px)
        result.offset_ms = best
        rms = result.rms_px
    else:
        rms = cost(best, True)
    curve = {off: c for (off, _), c in sorted(tried.items(), key=lambda kv: kv[0][1])}
    offsets = np.array(sorted(curve))
    return OffsetResult(best, rms, result, used, offsets, np.array([curve[o] for o in offsets]),
                        at_edge=min(best - lo, hi - best) < coarse)
