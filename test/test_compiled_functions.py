"""Point functions compiled to C: the same numbers as CasADi's virtual machine to the bit, the
same solve, a background compile that the next build picks up, and the virtual machine (with
its reason) wherever there is no compiler, a failed compile or a broken library."""
from __future__ import annotations

import time

import casadi as ca
import numpy as np
import pytest

from test_collocation import coupled_problem
from test_point_derivatives import _evaluate
from treadgait_ros.collocation import Method, SolverOptions, Transcription, require_success, solve_transcription
from treadgait_ros.collocation import compiled_functions as cf
from treadgait_ros.collocation.point_derivatives import CACHE_ENV


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "functions"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    monkeypatch.setenv(cf.COMPILE_ENV, "auto")
    return folder


def _wait_for_library(entry, timeout_s=120.0):
    deadline = time.monotonic() + timeout_s
    while (entry / cf.LOCK).exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    return (entry / cf.LIBRARY).is_file()


def test_a_body_cut_into_parts_computes_the_same_to_the_bit(tmp_path):
    x = ca.SX.sym("x", 4)
    y = ca.vertcat(*[ca.sin(x[i]) * ca.exp(x[(i + 1) % 4]) + ca.fmax(x[i], 0.3) for i in range(4)])
    f = ca.Function("piece", [x], [ca.jacobian(y, x), ca.hessian(ca.sum1(y * y), x)[0]], {"cse": True})
    generator = ca.CodeGenerator("piece.c", {"with_header": False, "avoid_stack": True})
    generator.add(f)
    code = generator.dump()
    cut = cf.split_body(code, statements=5)
    assert cut.count("casadi_f0_part") > 4 and cf.split_body(cut, statements=5) != code
    library = cf.compile_functions({"piece": f}, tmp_path / "piece.so")
    compiled = cf.load(library, {"piece": f})["piece"]
    for point in np.random.default_rng(0).normal(size=(5, 4)):
        for a, b in zip(f(point), compiled(point)):
            np.testing.assert_array_equal(a.full(), b.full())


def test_the_next_build_evaluates_compiled_and_solves_the_same(cache):
    first = Transcription(coupled_problem(), Method("radau", 8))
    assert first.nlp.evaluation == "virtual machine (compiling in the background)"
    entry = first.nlp.entry
    assert _wait_for_library(entry), (entry / cf.LOG).read_text()
    again = Transcription(coupled_problem(), Method("radau", 8))
    assert again.nlp.evaluation == "compiled C"
    for a, b in zip(_evaluate(first), _evaluate(again)):
        np.testing.assert_array_equal(a, b)
    options = SolverOptions(tol=1e-10)
    vm, c = (require_success(solve_transcription(tr, options=options)) for tr in (first, again))
    assert c.objective == vm.objective and c.iterations == vm.iterations
    np.testing.assert_array_equal(c["x"], vm["x"])


def test_a_running_compile_is_not_started_twice(cache):
    first = Transcription(coupled_problem(), Method("radau", 4))
    second = Transcription(coupled_problem(), Method("radau", 4))
    assert second.nlp.evaluation == "virtual machine (a compile is running in the background)"
    assert _wait_for_library(first.nlp.entry)


def test_without_a_compiler_the_virtual_machine_solves_and_says_why(cache, monkeypatch):
    monkeypatch.setenv("CC", "no-such-compiler-here")
    tr = Transcription(coupled_problem(), Method("radau", 4))
    assert tr.nlp.evaluation == "virtual machine (no C compiler: 'no-such-compiler-here' not on PATH)"
    with pytest.raises(cf.CompileError, match="no-such-compiler-here"):
        cf.compile_entry(tr.nlp.entry)
    again = Transcription(coupled_problem(), Method("radau", 4))   # the failure is remembered
    assert again.nlp.evaluation.startswith("virtual machine (compile failed: no C compiler")
    assert require_success(solve_transcription(again)).success


def test_a_compiler_error_is_reported_not_raised_by_the_build(cache, tmp_path, monkeypatch):
    broken = tmp_path / "cc"
    broken.write_text("#!/bin/sh\necho 'internal compiler error: out of memory' >&2\nexit 4\n")
    broken.chmod(0o755)
    monkeypatch.setenv("CC", str(broken))
    tr = Transcription(coupled_problem(), Method("radau", 4))
    with pytest.raises(cf.CompileError, match="exit 4.*out of memory"):
        cf.compile_entry(tr.nlp.entry)
    again = Transcription(coupled_problem(), Method("radau", 4))
    assert "out of memory" in again.nlp.evaluation and not (tr.nlp.entry / cf.LIBRARY).exists()


def test_a_broken_library_falls_back_to_the_virtual_machine(cache):
    tr = Transcription(coupled_problem(), Method("radau", 4))
    assert _wait_for_library(tr.nlp.entry)
    (tr.nlp.entry / cf.LIBRARY).write_bytes(b"not a shared library")
    again = Transcription(coupled_problem(), Method("radau", 4))
    assert again.nlp.evaluation.startswith("virtual machine (the compiled library does not load")
    assert require_success(solve_transcription(again)).success


def test_compiling_can_be_turned_off(cache, monkeypatch):
    monkeypatch.setenv(cf.COMPILE_ENV, "off")
    tr = Transcription(coupled_problem(), Method("radau", 4))
    assert tr.nlp.evaluation == f"virtual machine ({cf.COMPILE_ENV}=off)"
    assert not (tr.nlp.entry / cf.LOCK).exists() and not (tr.nlp.entry / cf.LOG).exists()


def test_the_compile_command_names_a_missing_compiler_and_fails(cache, monkeypatch, capsys):
    from treadgait_ros.cli.main import main
    monkeypatch.setenv("CC", "no-such-compiler-here")
    assert main(["compile"]) == 1
    out = capsys.readouterr().out
    for surface in ("treadmill", "overground"):
        assert f"predictive {surface}: no C compiler: 'no-such-compiler-here'" in out
