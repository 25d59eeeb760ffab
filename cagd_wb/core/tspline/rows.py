"""Per-control-point arrays that a refinement changes in a few rows: kept as blocks shared between versions.

T-splines are immutable values, and a local refinement (§15.7.5) changes a handful of control points and
Rule-1 vectors and appends a few new ones. Copying the whole ``(n, 3)`` points, ``(n,)`` weights, ``(n, 2)``
anchors and ``(n, p+2)`` knot vectors for that costs O(n) per insertion (about 10 MB on a 300 x 300 mesh).
:class:`Rows` is an immutable ``(n, ...)`` array stored as row blocks of ``BLOCK`` rows: a new version copies
only the blocks it changes (and the last block when it appends), and shares the others with its parent, so
an edit costs what it touches. The plain array is assembled on first use and kept (:meth:`Rows.array`).
"""
import numpy as np

BLOCK = 256  # a block of (p+2) int64 knot indices is 10 kB: what one changed row costs to copy


class Rows:
    """An immutable ``(n, ...)`` array in row blocks (see module). ``Rows.of(a)``; ``len``; ``array()``;
    ``take(idx)``; ``with_rows(idx, values, appended)`` returns the new version."""

    __slots__ = ("_blocks", "_n", "_full")

    def __init__(self, blocks, n, full=None):
        self._blocks, self._n, self._full = blocks, n, full

    @classmethod
    def of(cls, a):
        """Rows holding a copy-free, read-only view of ``a`` (the caller hands ``a`` over)."""
        if isinstance(a, Rows):
            return a
        a = np.asarray(a)
        if a.flags.writeable:
            a = a.copy()
            a.flags.writeable = False
        blocks = [a[i:i + BLOCK] for i in range(0, max(a.shape[0], 1), BLOCK)]
        return cls(blocks, a.shape[0], a)

    def __len__(self):
        return self._n

    @property
    def shape(self):
        return (self._n,) + self._blocks[0].shape[1:]

    def array(self):
        """The whole ``(n, ...)`` array, read-only (assembled on first use, then kept)."""
        if self._full is None:
            full = np.concatenate(self._blocks) if len(self._blocks) > 1 else self._blocks[0].copy()
            full.flags.writeable = False
            self._full = full
        return self._full

    def row(self, k):
        """Row ``k`` (a read-only view)."""
        if self._full is not None:
            return self._full[k]
        return self._blocks[k // BLOCK][k % BLOCK]

    def take(self, idx):
        """Rows ``idx`` (an integer array) as a new array, without assembling the whole."""
        idx = np.asarray(idx, dtype=np.int64)
        if self._full is not None:
            return self._full[idx]
        out = np.empty((idx.size,) + self._blocks[0].shape[1:], dtype=self._blocks[0].dtype)
        if idx.size <= 8:  # a few rows: plain indexing beats grouping by block
            for r, k in enumerate(idx.tolist()):
                out[r] = self._blocks[k // BLOCK][k % BLOCK]
            return out
        blk = idx // BLOCK
        order = np.argsort(blk, kind="stable")
        sb = blk[order]
        cut = np.flatnonzero(sb[1:] != sb[:-1]) + 1
        for a, b in zip(np.r_[0, cut].tolist(), np.r_[cut, sb.size].tolist()):
            sel = order[a:b]
            k = int(sb[a])
            out[sel] = self._blocks[k][idx[sel] - k * BLOCK]
        return out

    def with_rows(self, idx, values, appended=None):
        """A new version with rows ``idx`` set to ``values`` and the rows ``appended`` added at the end."""
        idx = np.asarray(idx, dtype=np.int64)
        values = np.asarray(values)
        blocks = list(self._blocks)
        n = self._n
        if appended is not None and len(appended):
            appended = np.asarray(appended, dtype=blocks[-1].dtype).reshape((-1,) + blocks[-1].shape[1:])
            last = blocks[-1] if n % BLOCK or n == 0 else blocks[-1][:0]
            if not (n % BLOCK or n == 0):
                blocks.append(last)
            grown = np.concatenate([last, appended[:BLOCK - last.shape[0]]])
            blocks[-1] = grown
            rest = appended[BLOCK - last.shape[0]:]
            for i in range(0, rest.shape[0], BLOCK):
                blocks.append(rest[i:i + BLOCK].copy())
            n += appended.shape[0]
        owned = set()
        if appended is not None and len(appended):
            owned = set(range((self._n // BLOCK), len(blocks)))  # fresh blocks: writable already
        for r, k in enumerate(idx.tolist()):
            b = k // BLOCK
            if b not in owned:
                blocks[b] = blocks[b].copy()
                owned.add(b)
            blocks[b][k - b * BLOCK] = values[r]
        for b in owned:
            blocks[b].flags.writeable = False
        return Rows(blocks, n)
