"""formsim.env: the space-environment toolbox, i.e. `formsim env <command>` with keyword
arguments as options (utc="...", model="almanac", lat=45 -> --utc ... --model almanac --lat 45),
returning its JSON as a dict. The CLI's own code (apps/formsim/env_command.cpp) runs inside the
_formsim extension, so the numbers are the CLI's, bit for bit, without starting a process.

    formsim.env.time(utc="2022-03-24T12:02:00")
    formsim.env.sun(utc="2006-04-02T00:00:00", model="almanac", frame="mod")
    formsim.env.moon(utc="2006-04-02T00:00:00")
    formsim.env.igrf(year=2025.5, lat=45, lon=-75, height_km=400)
    formsim.env.eclipse(utc="2024-03-20T12:00:00", r_eci_km=[-7000, 0, 0])  # see `formsim env eclipse --help`
"""
import json

from . import _formsim

__all__ = ["command", "time", "site", "sun", "sun_altaz", "sunrise", "moon", "igrf", "eclipse", "orbit"]


def _number(v):
    return repr(v) if isinstance(v, float) else str(v)


def command(name, **options):
    """`formsim env NAME --key value ...` as a dict; a bad option raises ValueError with its message.
    A list or tuple value is one comma-separated option (--r-eci-km=X,Y,Z), as the CLI takes it."""
    args = [name]
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            if value:
                args.append(flag)
        elif isinstance(value, (list, tuple)):
            args.append(flag + "=" + ",".join(_number(v) for v in value))
        else:
            args.append(flag + "=" + _number(value))
    return json.loads(_formsim.env(args))


def time(**options): return command("time", **options)
def site(**options): return command("site", **options)
def sun(**options): return command("sun", **options)
def sun_altaz(**options): return command("sun-altaz", **options)
def sunrise(**options): return command("sunrise", **options)
def moon(**options): return command("moon", **options)
def igrf(**options): return command("igrf", **options)
def eclipse(**options): return command("eclipse", **options)
def orbit(**options): return command("orbit", **options)
