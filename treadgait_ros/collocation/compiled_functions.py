"""A cache entry's point and derivative functions compiled to C by the system compiler.

CasADi's virtual machine evaluates the gait point's Hessian (184 k instructions) for 151 points
in 0.13 s; the same code compiled with gcc -O1 takes 0.032 s, with bit-identical results
(2026-12-18). As CasADi writes it, the Hessian is one C function body, on which gcc -O1 spent
more than 3.5 min and 12 GB before it was stopped. Written with its work vector in memory
(CasADi's avoid_stack) and its body cut into parts of PART_STATEMENTS statements, it compiles
in about a minute and 0.9 GB. Each function is one C file; the files compile in parallel (one
job a core) and link into one library in the entry (LIBRARY), renamed into place when whole.

Compiling takes a minute or two, so nothing waits for it: `compiled` returns the entry's library
when it holds one, else starts one compile of the entry in the background (a process of its own
at low priority, running `main`) and the caller evaluates with the virtual machine meanwhile;
the next process of the same problem loads the library. `compile_entries` compiles entries in
the foreground, all their files in one pool (`treadgait compile`). TREADGAIT_COMPILE: `auto`
(default) or `off` (never compile, never load). CC names the compiler (default `cc`); without
one, the virtual machine is used and the reason reported.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from contextlib import ExitStack
from pathlib import Path

import casadi as ca

from treadgait_ros.collocation.point_derivatives import CACHE_ENV

COMPILE_ENV = "TREADGAIT_COMPILE"
LIBRARY = "compiled.so"
LOCK = "compiling.lock"        # a compile of the entry is running (pid and start time inside)
FAILED = "compile_failed.txt"  # the last compile's error: not tried again for this entry
LOG = "compile.log"
STALE_LOCK_S = 3600.0          # a lock older than this is a dead compile's
PART_STATEMENTS = 2000
FLAGS = ("-O1", "-fPIC")
CACHE_OFF_HINT = f"{CACHE_ENV}=off"
_BODY = "static int casadi_f0("
_MAIN = f"import sys; from {__name__} import main; sys.exit(main(sys.argv[1:]))"


class CompileError(RuntimeError):
    """The compiler failed or is missing; the message says which and how."""


def compiler_name() -> str:
    """The C compiler asked for: CC, default cc."""
    return os.environ.get("CC", "cc")


def compiler() -> str | None:
    """The C compiler's path, None when there is none."""
    return shutil.which(compiler_name())


def enabled() -> bool:
    """Whether compiled functions are made and used (TREADGAIT_COMPILE is not 'off')."""
    return os.environ.get(COMPILE_ENV, "auto").strip().lower() != "off"


def split_body(code: str, statements: int = PART_STATEMENTS) -> str:
    """CasADi C code with the body of its one function cut into parts of `statements`
    statements, each a function of its own; the code as it is when it has no such body."""
    lines = code.split("\n")
    head = next((i for i, line in enumerate(lines) if line.startswith(_BODY)), None)
    if head is None:
        return code
    end = next(i for i in range(head + 1, len(lines)) if lines[i] == "}")
    body = lines[head + 1:end]
    if body[-1].strip() != "return 0;" or any(not re.match(r"  (w\[\d+\]=|if \(res\[)", line)
                                              for line in body[:-1]):
        return code   # not the straight-line form this cut relies on: compiled whole
    steps = body[:-1]
    parts = [steps[i:i + statements] for i in range(0, len(steps), statements)]
    signature = "(const casadi_real** arg, casadi_real** res, casadi_real* w)"
    out = lines[:head]
    for k, part in enumerate(parts):
        out += [f"static __attribute__((noinline)) void casadi_f0_part{k}{signature} {{", *part, "}"]
    out += [lines[head], *(f"  casadi_f0_part{k}(arg, res, w);" for k in range(len(parts))),
            "  return 0;", "}"]
    return "\n".join(out + lines[end + 1:])


def _run(command: list[str], what: str) -> None:
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode:
        raise CompileError(f"{what} failed ({' '.join(command[:2])} ..., exit {done.returncode}): "
                           f"{done.stderr.strip()[-500:]}")


def compile_libraries(targets: list[tuple[dict[str, ca.Function], Path]],
                      jobs: int | None = None) -> list[CompileError | None]:
    """Compile each (functions, library) target: its SX Functions, each exported under its own
    name, into its shared library, written whole or not at all. All targets' C files share one
    pool of `jobs` compiler processes (default one a core), largest first, so that the cores
    finish together. Per target: None, or the CompileError that stopped it."""
    cc = compiler()
    if cc is None:
        missing = CompileError(f"no C compiler: {compiler_name()!r} is not on PATH (set CC)")
        return [missing] * len(targets)
    errors: list[CompileError | None] = [None] * len(targets)
    with ExitStack() as stack:
        folders, sources = [], []
        for i, (functions, library) in enumerate(targets):
            folder = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix=".compile-", dir=library.parent)))
            folders.append(folder)
            for function in functions.values():
                source = folder / f"{function.name()}.c"
                generator = ca.CodeGenerator(source.name, {"with_header": False, "avoid_stack": True})
                generator.add(function)
                source.write_text(split_body(generator.dump()), encoding="utf-8")
                sources.append((i, source))
        sources.sort(key=lambda item: -item[1].stat().st_size)

        def compile_one(item) -> None:
            i, source = item
            if errors[i] is None:
                try:
                    _run([cc, *FLAGS, "-c", str(source), "-o", str(source.with_suffix(".o"))],
                         f"compiling {source.stem}")
                except CompileError as err:
                    errors[i] = err

        with ThreadPoolExecutor(max_workers=jobs or os.cpu_count() or 1) as pool:
            list(pool.map(compile_one, sources))
        for i, ((functions, library), folder) in enumerate(zip(targets, folders)):
            if errors[i] is None:
                linked = folder / LIBRARY
                try:
                    _run([cc, "-shared", *(str(folder / f"{f.name()}.o") for f in functions.values()),
                          "-o", str(linked)], "linking")
                    os.replace(linked, library)
                except CompileError as err:
                    errors[i] = err
    return errors


def compile_functions(functions: dict[str, ca.Function], library: Path, jobs: int | None = None) -> Path:
    """Compile `functions` into the shared library `library` (compile_libraries, one target);
    CompileError when the compiler is missing or fails."""
    error = compile_libraries([(functions, Path(library))], jobs)[0]
    if error is not None:
        raise error
    return Path(library)


def load(library: Path, functions: dict[str, ca.Function]) -> dict[str, ca.Function]:
    """The compiled twins of `functions` (key -> Function, found in the library by the
    function's own name); RuntimeError when one is not there. They may be differentiated by
    finite differences: CasADi's nlpsol builds a gradient function of the NLP (nlp_grad) that
    our solves never call (the NLP's own derivatives come from the derivative functions), and it
    cannot build it from functions without any derivative."""
    return {key: ca.external(function.name(), str(library), {"enable_fd": True})
            for key, function in functions.items()}


def compile_entries(entries: list[Path], jobs: int | None = None) -> list[CompileError | None]:
    """Compile every function stored in each derivative cache entry (its *.casadi files) into
    the entry's library, in the foreground, in one pool; per entry None or its CompileError,
    which is also written in the entry (FAILED) so that builds report it instead of retrying."""
    entries = [Path(e) for e in entries]
    targets = [({p.stem: ca.Function.load(str(p)) for p in sorted(e.glob("*.casadi"))}, e / LIBRARY)
               for e in entries]
    errors = compile_libraries(targets, jobs)
    for entry, error in zip(entries, errors):
        if error is None:
            (entry / FAILED).unlink(missing_ok=True)
        else:
            (entry / FAILED).write_text(str(error), encoding="utf-8")
    return errors


def compile_entry(entry: Path, jobs: int | None = None) -> Path:
    """Compile one entry (compile_entries); its library's path, or CompileError."""
    error = compile_entries([entry], jobs)[0]
    if error is not None:
        raise error
    return Path(entry) / LIBRARY


def _lock_is_live(lock: Path) -> bool:
    try:
        return time.time() - lock.stat().st_mtime < STALE_LOCK_S
    except OSError:
        return False


def start_background_compile(entry: Path) -> bool:
    """Start one low-priority compile of the entry unless one is already running; True when
    this call started it."""
    lock = Path(entry) / LOCK
    if _lock_is_live(lock):
        return False
    lock.unlink(missing_ok=True)
    try:
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except OSError:
        return False   # another process took it first (or the entry is not writable)
    with os.fdopen(fd, "w") as f:
        f.write(f"{os.getpid()} {time.time():.0f}\n")
    with open(Path(entry) / LOG, "w") as log:
        subprocess.Popen([sys.executable, "-c", _MAIN, str(entry)], stdin=subprocess.DEVNULL,
                         stdout=log, stderr=log, start_new_session=True,
                         preexec_fn=lambda: os.nice(10))
    return True


def compiled(entry: Path | None, functions: dict[str, ca.Function]) -> tuple[dict[str, ca.Function] | None, str]:
    """(the compiled twins of the entry's `functions` (key -> Function), or None; how they are
    evaluated: 'compiled C' or 'virtual machine (<why>)'). Starts a background compile when the
    entry has no library yet."""
    if not enabled():
        return None, f"virtual machine ({COMPILE_ENV}=off)"
    if entry is None:
        return None, f"virtual machine (the function cache is off: {CACHE_OFF_HINT})"
    library, failed = Path(entry) / LIBRARY, Path(entry) / FAILED
    if library.is_file():
        try:
            return load(library, functions), "compiled C"
        except RuntimeError as err:
            return None, f"virtual machine (the compiled library does not load: {err})"
    if failed.is_file():
        return None, (f"virtual machine (compile failed: {failed.read_text(encoding='utf-8').strip()}; "
                      f"delete {failed} to try again)")
    if compiler() is None:
        return None, f"virtual machine (no C compiler: {compiler_name()!r} not on PATH)"
    started = start_background_compile(Path(entry))
    return None, "virtual machine (" + ("compiling in the background" if started else
                                        "a compile is running in the background") + ")"


def main(argv: list[str]) -> int:
    """The background compile of one entry (argv: [ENTRY]); exit code 0 when compiled."""
    entry = Path(argv[0])
    try:
        compile_entry(entry, jobs=1)
    except CompileError as err:
        print(err, file=sys.stderr)
        return 1
    finally:
        (entry / LOCK).unlink(missing_ok=True)
    return 0
