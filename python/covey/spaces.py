"""Spaces with gymnasium's attributes and methods (shape, dtype, low/high, n, sample(), contains(),
seed()), so code written for gymnasium spaces works with covey's unchanged. covey's own: gymnasium
is not a Debian package."""
import numpy as np


class Space:
    def __init__(self, shape, dtype, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Reseeds sample(); returns [seed] as gymnasium does."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    @property
    def np_random(self):
        return self._np_random

    def __contains__(self, x):
        return self.contains(x)


class Discrete(Space):
    """The integers start, ..., start + n - 1 (covey's are from 0)."""

    def __init__(self, n, start=0, seed=None):
        if int(n) < 1:
            raise ValueError(f"Discrete needs n >= 1, got {n}")
        super().__init__((), np.int64, seed)
        self.n = int(n)
        self.start = int(start)

    def sample(self, mask=None):
        if mask is not None:
            legal = np.flatnonzero(np.asarray(mask, dtype=np.int8))
            if legal.size == 0:
                raise ValueError("Discrete.sample: the mask allows no action")
            return int(self.start + self._np_random.choice(legal))
        return int(self.start + self._np_random.integers(self.n))

    def contains(self, x):
        if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return self.start <= v < self.start + self.n

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start


class Box(Space):
    """Arrays of `shape` between low and high (scalars or arrays of that shape), float32 by default."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        if shape is None:
            shape = np.shape(low) if np.shape(low) != () else np.shape(high)
        super().__init__(shape, dtype, seed)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low must not exceed high")

    def is_bounded(self, manner="both"):
        below, above = bool(np.all(np.isfinite(self.low))), bool(np.all(np.isfinite(self.high)))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self, mask=None):
        """Uniform where both bounds are finite; normal, or shifted exponential, where one is not."""
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        both = np.isfinite(low) & np.isfinite(high)
        only_low = np.isfinite(low) & ~np.isfinite(high)
        only_high = ~np.isfinite(low) & np.isfinite(high)
        neither = ~np.isfinite(low) & ~np.isfinite(high)
        out[both] = self._np_random.uniform(low[both], high[both])
        out[only_low] = low[only_low] + self._np_random.exponential(size=int(only_low.sum()))
        out[only_high] = high[only_high] - self._np_random.exponential(size=int(only_high.sum()))
        out[neither] = self._np_random.normal(size=int(neither.sum()))
        return out.astype(self.dtype)

    def contains(self, x):
        try:
            a = np.asarray(x)
        except (TypeError, ValueError):
            return False
        if a.shape != self.shape or not np.can_cast(a.dtype, self.dtype, casting="same_kind"):
            return False
        return bool(np.all(a >= self.low) and np.all(a <= self.high))  # NaN is in no Box

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))


def from_spec(space):
    """The space a covey spec's {"type": "Discrete", "n"} or {"type": "Box", ...} describes."""
    if space["type"] == "Discrete":
        return Discrete(space["n"])
    shape = tuple(space["shape"])

    def bound(values):
        v = np.asarray(values, dtype=np.float32).reshape(-1)
        return v.reshape(shape) if v.size == int(np.prod(shape)) else np.full(shape, v[0], dtype=np.float32)

    return Box(bound(space["low"]), bound(space["high"]), shape)
