"""A PPO run's checkpoint, ``ppo-checkpoint.zip``: what ``evofql train --learner ppo
--resume`` continues from, bit for bit.

Written after each attempt's other files (atomically, :func:`evofql.training.files.write_atomic`),
it holds, as members of one uncompressed zip (no pickle anywhere):

- ``checkpoint.json``: format and version, the run's settings (``config``, to refuse a resume
  with other settings), the number of attempts done and the lengths of the append-only files
  after them (``attempts.csv``: a resumed run cuts it back to this), the step and update counts and
  the state of NumPy's global stream (:meth:`evofql.learners.ppo.agent.PPOAgent.learning_state`);
- ``model.zip``: the model as SB3's ``save`` writes it (parameters, optimizer state,
  settings) at the end of the attempt, whether or not PPO updated in it;
- ``arrays.npz``: the filled part of the rollout buffer and torch's random state.

The model is stored whole in each checkpoint, not referred to in ``ppo-model.zip``, so that a
kill between the two files cannot pair a model with the buffer of another attempt.
"""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from evofql.learners.ppo.config import PPOConfig
from evofql.training import files
from evofql.training.checkpoint_checks import check_appended, check_rows
from evofql.training.files import CheckpointError
from evofql.training.run_dir import ATTEMPT_INTEGERS, ATTEMPT_NUMBERS, RunDir

BUFFER_FIELDS = ("observations", "actions", "rewards", "episode_starts", "values", "log_probs")
"""The fields of SB3's rollout buffer that :meth:`~evofql.learners.ppo.agent.PPOAgent.observe` fills
(the returns and advantages are computed from them at each update)."""
RECURRENT_BUFFER_FIELDS = ("hidden_states_pi", "cell_states_pi", "hidden_states_vf",
                           "cell_states_vf")
"""The LSTM states that sb3-contrib's recurrent buffer holds beside them, each step's."""


def buffer_fields(recurrent: bool) -> tuple[str, ...]:
    """The rollout buffer's fields a checkpoint holds (:attr:`PPOSettings.recurrent
    <evofql.learners.ppo.config.PPOSettings.recurrent>`: with the LSTM states)."""
    return BUFFER_FIELDS + (RECURRENT_BUFFER_FIELDS if recurrent else ())
FORMAT = "evofql-ppo-checkpoint"
VERSION = 2
"""1: the rows of ``attempts.csv`` in the checkpoint; 2: the attempts done and the lengths of
the append-only files instead (:meth:`~evofql.training.attempt_run.AttemptRun.appended_state`),
so the checkpoint does not grow with the run. Both are read."""
STATE, MODEL, ARRAYS = "checkpoint.json", "model.zip", "arrays.npz"
"""The members of the checkpoint."""
PARTS = {1: ("config", "rows", "num_updates", "num_timesteps", "numpy_rng"),
         2: ("config", "attempts_done", "appended", "num_updates", "num_timesteps",
             "numpy_rng")}
"""The keys of its ``checkpoint.json`` beside the format and version, by version."""
_DATE = (1980, 1, 1, 0, 0, 0)
"""Every member's time stamp (the zip's earliest), so that equal states give equal files."""


def numpy_state(saved: dict[str, Any]) -> tuple:
    """The tuple ``np.random.set_state`` takes, from the JSON-able dict of
    :meth:`~evofql.learners.ppo.agent.PPOAgent.learning_state`'s ``numpy_rng``."""
    return (saved["kind"], np.asarray(saved["keys"], np.uint32), saved["position"],
            saved["has_gauss"], saved["cached_gaussian"])


def save(path: Path, config: dict[str, Any], appended: dict[str, Any], model: bytes,
         learning_state: dict[str, Any]) -> None:
    """Write the checkpoint of a run of ``config`` after the attempts ``appended`` counts
    (:meth:`~evofql.training.attempt_run.AttemptRun.appended_state`): its ``model`` (SB3's
    ``save``) and the agent's :meth:`~evofql.learners.ppo.agent.PPOAgent.learning_state`."""
    state = {"format": FORMAT, "version": VERSION, "config": config, **appended,
             **{k: learning_state[k] for k in ("num_updates", "num_timesteps", "numpy_rng")}}
    arrays = io.BytesIO()
    np.savez(arrays, torch_rng=learning_state["torch_rng"],
             **{f"buffer.{name}": array for name, array in learning_state["buffer"].items()})
    data = io.BytesIO()
    with zipfile.ZipFile(data, "w", zipfile.ZIP_STORED) as archive:
        for name, content in ((STATE, json.dumps(state).encode()), (MODEL, model),
                              (ARRAYS, arrays.getvalue())):
            archive.writestr(zipfile.ZipInfo(name, date_time=_DATE), content)
    files.write_atomic(path, data.getvalue())


def load(path: Path) -> dict[str, Any]:
    """The checkpoint at ``path``: ``checkpoint.json``'s keys, ``model`` (bytes) and
    ``learning_state`` (for :meth:`~evofql.learners.ppo.agent.PPOAgent.restore_learning_state`).

    Raises :class:`~evofql.training.files.CheckpointError` naming ``path`` and what is wrong
    when it is not a PPO checkpoint of this version or a part is damaged."""
    try:
        with zipfile.ZipFile(path) as archive:
            members = {name: archive.read(name) for name in archive.namelist()}
    except FileNotFoundError:
        raise CheckpointError(f"{path}: no PPO checkpoint") from None
    except (zipfile.BadZipFile, OSError, EOFError) as error:
        raise CheckpointError(f"{path}: not a readable PPO checkpoint ({error})") from None
    missing = [m for m in (STATE, MODEL, ARRAYS) if m not in members]
    if missing:
        raise CheckpointError(f"{path}: damaged PPO checkpoint, missing {', '.join(missing)}")
    try:
        state = json.loads(members[STATE])
        with np.load(io.BytesIO(members[ARRAYS]), allow_pickle=False) as saved:
            arrays = dict(saved)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as error:
        raise CheckpointError(f"{path}: damaged PPO checkpoint ({error})") from None
    model = members[MODEL]
    files.check_checkpoint_header(state, path, name="PPO checkpoint", format=FORMAT,
                                  parts=PARTS)
    fields = _check(path, state, arrays)
    learning_state = {
        "buffer": {name: arrays[f"buffer.{name}"] for name in fields},
        "torch_rng": arrays["torch_rng"],
        **{k: state[k] for k in ("num_updates", "num_timesteps", "numpy_rng")}}
    return {**state, "model": model, "learning_state": learning_state}


def _check(path: Path, state: dict[str, Any], arrays: dict[str, np.ndarray]
           ) -> tuple[str, ...]:
    """The parts' types, and the buffer's fields the run's config needs (returned); whether
    the buffer fits the agent is
    :meth:`~evofql.learners.ppo.agent.PPOAgent.restore_learning_state`'s to say."""
    def fail(key: str, reason: str) -> CheckpointError:
        return CheckpointError(f"{path}: damaged PPO checkpoint ({key}: {reason})")

    try:
        config = PPOConfig.from_dict(state["config"])
    except (ValueError, TypeError, AttributeError) as error:
        raise fail("config", str(error)) from None
    if state["version"] == 1:
        check_rows(state["rows"], path, config.num_attempts,
                   row_integers=ATTEMPT_INTEGERS, row_numbers=ATTEMPT_NUMBERS)
    else:
        check_appended(state, path, config.num_attempts, RunDir.APPENDED)
    for key in ("num_updates", "num_timesteps"):
        value = state[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise fail(key, f"expected a count, got {value!r}")
    try:
        np.random.RandomState().set_state(numpy_state(state["numpy_rng"]))
    except (TypeError, ValueError, KeyError, OverflowError) as error:
        raise fail("numpy_rng", f"not a NumPy random state ({error})") from None
    fields = buffer_fields(config.ppo.recurrent)
    names = ["torch_rng", *(f"buffer.{name}" for name in fields)]
    missing = [name for name in names if name not in arrays]
    if missing:
        raise fail(ARRAYS, f"missing {', '.join(missing)}")
    if arrays["torch_rng"].dtype != np.uint8 or arrays["torch_rng"].ndim != 1:
        raise fail("torch_rng", "expected a flat uint8 array")
    return fields
