"""Checkpoints of long runs: the chunks simulated so far and the state to resume from.

A checkpoint is a folder (``<result>.parts`` by the CLI) holding

- ``meta.json`` — format version, scenario name and the SHA-256 of the
  scenario TOML the run belongs to;
- ``block_000000.npz``, ``block_000001.npz``, … — the channels of the chunks
  simulated so far, a block every ``every_s`` of simulated time (numpy
  ``.npz`` of plain arrays, read without unpickling);
- ``state.json`` — the model and controller state after the last block,
  written after the block (by an atomic rename), so it always matches the
  blocks on disk.

:class:`Checkpoint` is the chunk store of :func:`drivetrain.simulation.run_model`:
a run interrupted by Ctrl-C returns a Result with everything simulated; a run
that crashed or was killed leaves the folder behind, and running the same
scenario with the same checkpoint resumes from the last block.

Only whole chunks reach the disk. A chunk cut short (Ctrl-C stops the model
at its next controller update, a failure at the failing one) is part of the
Result but not of the checkpoint, whose state stays at the end of the chunk
before: the resumed run integrates that chunk again from its start, with the
step the model chose there and on the same chunk boundaries, so the resumed
series equals an uninterrupted run sample for sample (a state saved mid-chunk
would start the next chunk, and its step, at another time).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tomllib
from pathlib import Path

import numpy as np

__all__ = ["Checkpoint", "CheckpointError"]

FORMAT_VERSION = 2  # 2: the driveline's held inputs grew (gear release, clutch ramp)


class CheckpointError(ValueError):
    """A checkpoint folder that does not belong to the scenario, or is damaged."""


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


class Checkpoint:
    """Chunk store on disk with the state needed to resume.

    Parameters
    ----------
    folder : str or Path
        Checkpoint folder (created if missing).
    scenario_toml : str
        The scenario as TOML text; an existing checkpoint of another scenario
        is an error.
    every_s : float [s]
        Simulated time per block written to disk.

    Attributes
    ----------
    state : dict or None
        The saved model state to resume from (None for a fresh run).
    resumed_from : float [s]
        Simulated time the saved state reached (0 for a fresh run).

    Notes
    -----
    The chunk-store protocol of :func:`drivetrain.simulation.run_model`:
    ``append(chunk, model)`` per chunk, ``close(model)`` at the end of the
    run, ``channels()`` for the Result.
    """

    def __init__(self, folder, scenario_toml: str, every_s: float = 10.0):
        self.folder = Path(folder)
        self.every_s = float(every_s)
        self._digest = hashlib.sha256(scenario_toml.encode()).hexdigest()
        self._pending: list[dict] = []
        self._pending_since = None
        self._pending_state = None
        self._cut_short: dict | None = None
        self.state = None
        self.resumed_from = 0.0
        meta_path = self.folder / "meta.json"
        if meta_path.exists():
            meta = json.loads(meta_path.read_text())
            if meta.get("format") != FORMAT_VERSION:
                raise CheckpointError(
                    f"{self.folder}: checkpoint of format {meta.get('format')!r}, written by "
                    f"another version of the models (this one reads format {FORMAT_VERSION}); "
                    "delete the folder or choose another output folder"
                )
            if meta.get("scenario_sha256") != self._digest:
                raise CheckpointError(
                    f"{self.folder}: checkpoint of another scenario ({meta.get('scenario')!r}, "
                    f"sha256 {str(meta.get('scenario_sha256'))[:12]}…); delete the folder or "
                    "choose another output folder"
                )
            state_path = self.folder / "state.json"
            if state_path.exists():
                self.state = json.loads(state_path.read_text())
                self.resumed_from = float(self.state["time"])
        else:
            self.folder.mkdir(parents=True, exist_ok=True)
            name = tomllib.loads(scenario_toml).get("name", "")
            _write_atomic(
                meta_path,
                json.dumps(
                    {"format": FORMAT_VERSION, "scenario": name, "scenario_sha256": self._digest}
                ),
            )

    @property
    def _blocks(self) -> int:
        return 0 if self.state is None else int(self.state["blocks"])

    def append(self, chunk: dict, model) -> None:
        """Take one chunk; write a block (and the model state) every ``every_s``.

        A chunk after which ``model.failure`` is set was cut short (stopped or
        failed): it is kept for :meth:`channels` only, and the whole chunks
        before it are written with the state they ended in.
        """
        if model.failure is not None:
            self._cut_short = chunk
            self.flush()
            return
        if self._pending_since is None:
            self._pending_since = self.resumed_from if self.state else float(chunk["t"][0])
        self._pending.append(chunk)
        self._pending_state = model.checkpoint_state()
        if float(chunk["t"][-1]) - self._pending_since >= self.every_s - 1e-9:
            self.flush()

    def close(self, model) -> None:
        """End of a run (finished, failed or interrupted): write the whole chunks pending."""
        self.flush()

    def flush(self) -> None:
        """Write the whole chunks taken since the last block, then the state after them."""
        if not self._pending:
            return
        block = {
            name: np.concatenate([c[name] for c in self._pending]) for name in self._pending[0]
        }
        index = self._blocks
        path = self.folder / f"block_{index:06d}.npz"
        tmp = self.folder / f"block_{index:06d}.tmp.npz"
        np.savez(tmp, **block)
        os.replace(tmp, path)
        state = {**self._pending_state, "blocks": index + 1}
        _write_atomic(self.folder / "state.json", json.dumps(state))
        self.state = state
        self.resumed_from = float(state["time"])
        self._pending = []
        self._pending_since = None
        self._pending_state = None

    def channels(self) -> dict[str, np.ndarray]:
        """All channels on disk, pending and of a chunk cut short, concatenated in time."""
        parts = []
        for index in range(self._blocks):
            path = self.folder / f"block_{index:06d}.npz"
            try:
                with np.load(path, allow_pickle=False) as data:
                    parts.append({name: data[name] for name in data.files})
            except (OSError, ValueError) as err:
                raise CheckpointError(f"{path}: unreadable checkpoint block ({err})") from None
        parts.extend(self._pending)
        if self._cut_short is not None:
            parts.append(self._cut_short)
        if not parts:
            raise CheckpointError(f"{self.folder}: the checkpoint holds no samples yet")
        return {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}

    def remove(self) -> None:
        """Delete the checkpoint folder (after the result file is written)."""
        shutil.rmtree(self.folder, ignore_errors=True)
