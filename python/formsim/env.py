"""formsim.env: the space-environment toolbox, i.e. `formsim env <command>` with keyword
arguments as options (utc="...", model="almanac", lat=45 -> --utc ... --model almanac --lat 45),
returning its JSON as a dict. The same executable and code as the CLI, so the same numbers.

    formsim.env.time(utc="2022-03-24T12:02:00")
    formsim.env.sun(utc="2006-04-02T00:00:00", model="almanac", frame="mod")
    formsim.env.moon(utc="2006-04-02T00:00:00")
    formsim.env.igrf(year=2025.5, lat=45, lon=-75, height_km=400)
    formsim.env.eclipse(...)          # see `formsim env eclipse --help`
"""
import json
import os
import shutil
import subprocess

__all__ = ["command", "time", "site", "sun", "sun_altaz", "sunrise", "moon", "igrf", "eclipse", "orbit"]


def _executable():
    if os.environ.get("FORMSIM_EXECUTABLE"):
        return os.environ["FORMSIM_EXECUTABLE"]
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "executable.txt")
    if os.path.isfile(here):  # the build tree: the formsim built with this module
        with open(here) as f:
            path = f.read().strip()
        if os.path.isfile(path):
            return path
    found = shutil.which("formsim")
    if not found:
        raise RuntimeError("formsim.env: no formsim executable (set FORMSIM_EXECUTABLE or put formsim on PATH)")
    return found


def command(name, **options):
    """`formsim env NAME --key value ...` as a dict; a bad option raises ValueError with its message."""
    args = [_executable(), "env", name]
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            if value:
                args.append(flag)
        elif isinstance(value, (list, tuple)):
            args += [flag] + [repr(v) if isinstance(v, float) else str(v) for v in value]
        else:
            args += [flag, repr(value) if isinstance(value, float) else str(value)]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise ValueError(p.stderr.strip())
    return json.loads(p.stdout)


def time(**options): return command("time", **options)
def site(**options): return command("site", **options)
def sun(**options): return command("sun", **options)
def sun_altaz(**options): return command("sun-altaz", **options)
def sunrise(**options): return command("sunrise", **options)
def moon(**options): return command("moon", **options)
def igrf(**options): return command("igrf", **options)
def eclipse(**options): return command("eclipse", **options)
def orbit(**options): return command("orbit", **options)
