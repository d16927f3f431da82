"""Fuzzing of every case's parameters and scheme options through the command line, and
of ``sweep`` and ``validate`` with their sizes, workers and threads: non-finite, huge,
tiny, negative and mistyped values. Each gives a finished run or a one-line error with
exit 2, never a traceback, and never a run that outlives its bounds (``--max-wall``)."""

import dataclasses
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sph.config import all_options
from validation.case import case_names, get_case
from validation.cli import main

pytestmark = pytest.mark.unit
VALUES = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "1e300", "1e-300", "-1", "0", "abc", "", "1,2",
                     "true", "3"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**6, 10**6).map(str))
OPTIONS = sorted(all_options())


def _args(data, name):
    case = get_case(name)
    fields = [f.name for f in dataclasses.fields(case.Params)]
    sets = data.draw(st.lists(st.sampled_from(fields), max_size=2, unique=True))
    opts = data.draw(st.lists(st.sampled_from(OPTIONS), max_size=2, unique=True))
    args = []
    for key in sets:
        args += ["--set", f"{key}={data.draw(VALUES)}"]
    for key in opts:
        args += ["--option", f"{key}={data.draw(VALUES)}"]
    return args


def _check(code, err):
    assert code in (0, 1, 2), code
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: "), err


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
@given(name=st.sampled_from(case_names()),
       scheme=st.sampled_from(["wcsph", "muller", "dfsph"]), data=st.data())
def test_fuzzed_values_in_a_dry_run(name, scheme, data, capsys):
    code = main(["run", name, "--scheme", scheme, "--dry-run", *_args(data, name)])
    _check(code, capsys.readouterr().err)


@settings(max_examples=5, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
@given(name=st.sampled_from(case_names()), data=st.data())
def test_fuzzed_runs_finish_within_their_bound(name, data, capsys, tmp_path_factory):
    out = tmp_path_factory.mktemp("fuzz")
    start = time.perf_counter()
    code = main(["run", name, "--quiet", "--max-wall", "4", "--out", str(out),
                 *_args(data, name)])
    elapsed = time.perf_counter() - start
    _check(code, capsys.readouterr().err)
    # 4 s of estimated work; the estimate is rough, compiling a new pass takes ~30 s
    assert elapsed < 4 * 5 + 60, elapsed


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
@given(name=st.sampled_from(case_names()), data=st.data())
def test_fuzzed_sweeps_in_a_dry_run(name, data, capsys):
    sizes = data.draw(st.lists(VALUES, min_size=1, max_size=3))
    extra = []
    for flag in data.draw(st.lists(st.sampled_from(["--workers", "--threads", "--t-end"]),
                                   max_size=2, unique=True)):
        extra += [flag, data.draw(VALUES)]
    code = main(["sweep", name, "--dry-run", "--dx", *sizes, *extra, *_args(data, name)])
    _check(code, capsys.readouterr().err)


@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
@given(name=st.sampled_from(case_names()), workers=VALUES, threads=VALUES)
def test_fuzzed_validates_in_a_dry_run(name, workers, threads, capsys):
    code = main(["validate", "--quick", "--dry-run", "--case", name, "--workers", workers,
                 "--threads", threads])
    _check(code, capsys.readouterr().err)
