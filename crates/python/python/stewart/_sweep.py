"""Many runs over any :class:`concurrent.futures.Executor`: :func:`sweep`."""

from __future__ import annotations

import os
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any, Iterable, List, Mapping, Optional, Union

from ._simulations import ClimbResult, Scenario, SuspensionResult, climb, suspension
from ._args import shown
from .errors import InputError

__all__ = ["ClimbJob", "SuspensionJob", "Job", "sweep", "run_job"]


@dataclass(frozen=True)
class ClimbJob:
    """One :func:`~stewart.climb` run: its arguments, picklable."""

    scenario: Scenario = None
    structure: Union[str, "os.PathLike[str]", Mapping[str, Any], None] = None
    seed: Optional[int] = None
    fk: Optional[str] = None
    predictor: Optional[str] = None

    def run(self) -> ClimbResult:
        """Runs the climb."""
        return climb(
            self.scenario,
            structure=self.structure,
            seed=self.seed,
            fk=self.fk,
            predictor=self.predictor,
        )


@dataclass(frozen=True)
class SuspensionJob:
    """One :func:`~stewart.suspension` run: its arguments, picklable."""

    scenario: Scenario = None
    controller: Optional[str] = None
    seed: Optional[int] = None
    duration: Optional[float] = None

    def run(self) -> SuspensionResult:
        """Runs the simulation."""
        return suspension(
            self.scenario, controller=self.controller, seed=self.seed, duration=self.duration
        )


Job = Union[ClimbJob, SuspensionJob]


def run_job(job: Job) -> Union[ClimbResult, SuspensionResult]:
    """Runs one job (the function :func:`sweep` hands to the executor)."""
    if not isinstance(job, (ClimbJob, SuspensionJob)):
        raise InputError(
            f"a job must be a stewart.ClimbJob or stewart.SuspensionJob, not {type(job).__name__}"
        )
    return job.run()


def sweep(
    jobs: Iterable[Job], executor: Optional[Executor] = None
) -> List[Union[ClimbResult, SuspensionResult]]:
    """Runs ``jobs`` and returns their results in the same order.

    Without ``executor`` they run one after the other in this process; with one (a
    :class:`~concurrent.futures.ProcessPoolExecutor`, Dask's ``client.get_executor()``,
    Ray's ``ray.util.ActorPool``-backed or any other
    :class:`~concurrent.futures.Executor`) they are submitted to it. Each run is
    deterministic (seeded), so the results do not depend on where they ran. The first
    failed job's exception is raised.

    >>> import stewart
    >>> jobs = [stewart.ClimbJob({"structure": {"kind": "straight", "length": 1.5,
    ...     "radius": 0.15}}, seed=s) for s in (1, 2)]
    >>> [r.summary["seed"] for r in stewart.sweep(jobs)]
    [1, 2]
    """
    try:
        jobs = list(jobs)
    except TypeError:
        raise InputError(
            f"jobs = {shown(jobs)} must be an iterable of jobs, not {type(jobs).__name__}"
        ) from None
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise InputError(
            f"executor = {shown(executor)} must be a concurrent.futures.Executor "
            f"(with submit), not {type(executor).__name__}"
        )
    for j in jobs:
        if not isinstance(j, (ClimbJob, SuspensionJob)):
            raise InputError(
                f"a job must be a stewart.ClimbJob or stewart.SuspensionJob, not {type(j).__name__}"
            )
    if executor is None:
        return [run_job(j) for j in jobs]
    futures = [executor.submit(run_job, j) for j in jobs]
    return [f.result() for f in futures]
