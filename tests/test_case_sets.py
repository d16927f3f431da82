"""Named parameter sets (``validation.case_sets``): a set is a case of its own to the
harness, at its values, with its own files, and bad names get one-line errors."""

from __future__ import annotations

import dataclasses

import pytest

from validation.case import CASES_DIR, case_dir, case_names, get_case, optional_part
from validation.case_sets import ParameterSet, with_defaults
from validation.params import InputError
from validation.plan import job_cases

pytestmark = pytest.mark.unit

FOLDER, KEY = "lid_driven_cavity", "re1000"
NAME = f"{FOLDER}-{KEY}"


def test_a_set_is_a_case_at_its_values():
    base, at = get_case(FOLDER), get_case(NAME)
    assert at.NAME == NAME and at.Params().Re == 1000.0 and at.Params().t_end == 40.0
    assert base.Params().Re == 100.0  # the folder's own defaults are untouched
    assert at.Params().dx == base.Params().dx and at.setup is base.setup
    assert at.Params(Re=400.0).Re == 400.0  # --set still reaches every field
    assert dataclasses.is_dataclass(at.Params) and "Re = 1000" in at.__doc__
    assert at.SWEEP == (4.0, 2.0, 1.0) and at.GATES is at.SET.gates != base.GATES
    assert [g.metric for g in at.GATES] == [g.metric for g in base.GATES]


def test_sets_are_listed_after_their_folder_and_only_when_asked():
    names = case_names(sets=True)
    assert NAME not in case_names() and names.index(NAME) == names.index(FOLDER) + 1
    assert NAME in job_cases(quick=False) and NAME not in job_cases(quick=True)


def test_a_set_keeps_its_own_files_beside_its_folder():
    assert case_dir(NAME) == CASES_DIR / FOLDER / KEY
    assert case_dir(FOLDER) == CASES_DIR / FOLDER
    assert optional_part(get_case(NAME), "plots") is optional_part(get_case(FOLDER), "plots")
    assert optional_part(get_case(NAME), "foam").GATES == get_case(NAME).SET.grid_gates["foam"]


def test_a_set_may_give_the_grid_set_ups_their_own_gates():
    class Module:
        NAME, Params, GATES = FOLDER, get_case(FOLDER).Params, []

    from validation.case_sets import CaseWithSet

    at = CaseWithSet(Module, "x", ParameterSet({"Re": 400.0}, "why",
                                               grid_gates={"foam": ["g"]}))
    assert optional_part(at, "foam").GATES == ["g"]
    assert optional_part(at, "foam").CELLS == optional_part(get_case(FOLDER), "foam").CELLS
    assert optional_part(at, "gerris").GATES == optional_part(get_case(FOLDER), "gerris").GATES


@pytest.mark.parametrize("name, words", [
    (f"{FOLDER}-re5", ["no parameter set 're5'", "re1000"]),
    ("cavity-re1000", ["unknown case", NAME]),
])
def test_an_unknown_set_is_one_line(name, words):
    with pytest.raises(InputError) as err:
        get_case(name)
    assert "\n" not in str(err.value) and all(w in str(err.value) for w in words)


def test_a_value_that_is_no_parameter_is_refused_by_name():
    with pytest.raises(InputError, match="Reynolds not among the case's parameters"):
        with_defaults(get_case(FOLDER).Params, {"Reynolds": 1000.0})
