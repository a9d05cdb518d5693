#!/usr/bin/env python3
"""Include-direction check of docs/ARCHITECTURE.md: a file may include only headers of its own layer
or of the layers below it, even header-only (the configure-time and ldd checks see only linking).

    check_includes.py ROOT          checks every .hpp/.cpp/.h under ROOT's layer folders
    check_includes.py --self-test   plants an upward include in a scratch tree and expects a failure

Every project include is written from the repository root ("vehicle/attitude.hpp"), so the first
path part names the layer. Prints one line per violation ("file:line: includes X: reason").
"""
import os
import re
import sys
import tempfile

# Project folders each layer may include, bottom to top. messaging/ sits beside the models: it knows
# only its own types; the processes (apps/) join the two.
ALLOWED = {
    "environment": {"environment"},
    "vehicle": {"environment", "vehicle"},
    "coordinator": {"environment", "vehicle", "coordinator"},
    "sim": {"environment", "vehicle", "coordinator", "sim"},
    "messaging": {"messaging"},
    "apps": {"environment", "vehicle", "coordinator", "sim", "messaging", "apps", "formsim"},
}
PROJECT_FOLDERS = set(ALLOWED) | {"idl", "tests", "bench", "formsim"}

# Third-party headers (<...>) a layer must not include.
DDS = ("dds/", "fastdds/", "fastrtps/", "fastcdr/", "cyclonedds/", "iceoryx")
FORBIDDEN_SYSTEM = {
    "environment": DDS + ("CLI/", "toml++/", "nlohmann/", "openssl/"),
    "vehicle": DDS + ("CLI/", "toml++/", "nlohmann/", "openssl/"),
    "coordinator": DDS + ("CLI/", "toml++/", "nlohmann/", "openssl/"),
    "sim": DDS + ("CLI/",),
    "messaging": ("CLI/", "toml++/"),
    "apps": DDS,
}
# The only places that may see a vendor's API or its generated types: the two back ends (and the
# messaging tests that check them against the vendors' own calls).
VENDOR_PLACES = ("messaging/fastdds/", "messaging/cyclonedds/", "messaging/test/")
GENERATED_VENDOR = ("fastdds/", "cyclonedds/")  # "fastdds/formsim.h": the generated types

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def check_file(root, rel):
    layer = rel.split("/", 1)[0]
    problems = []
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        for n, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, target = m.groups()
            vendor_ok = rel.startswith(VENDOR_PLACES)
            if kind == '"':
                first = target.split("/", 1)[0] if "/" in target else ""
                if target.startswith(GENERATED_VENDOR) and not vendor_ok:
                    problems.append(f"{rel}:{n}: includes \"{target}\": generated DDS types belong to "
                                    "messaging/fastdds/ and messaging/cyclonedds/ only")
                elif first in PROJECT_FOLDERS and not target.startswith(GENERATED_VENDOR) \
                        and first not in ALLOWED[layer]:
                    problems.append(f"{rel}:{n}: includes \"{target}\": {layer}/ may include only "
                                    + ", ".join(sorted(ALLOWED[layer])) + " (layers point down)")
            else:
                for bad in FORBIDDEN_SYSTEM[layer]:
                    if target.startswith(bad) and not (bad in DDS and vendor_ok):
                        problems.append(f"{rel}:{n}: includes <{target}>: not in the {layer} layer "
                                        "(docs/ARCHITECTURE.md)")
    return problems


def check_tree(root):
    problems = []
    count = 0
    for layer in ALLOWED:
        base = os.path.join(root, layer)
        for dirpath, _, files in os.walk(base):
            for name in sorted(files):
                if name.endswith((".hpp", ".cpp", ".h")):
                    rel = os.path.relpath(os.path.join(dirpath, name), root).replace(os.sep, "/")
                    problems += check_file(root, rel)
                    count += 1
    return count, problems


def self_test():
    cases = [("vehicle/x.hpp", '#include "sim/scenario.hpp"\n'),          # upward, header-only
             ("environment/y.hpp", '#include "messaging/types.hpp"\n'),   # into messaging
             ("coordinator/z.cpp", "#include <fastdds/dds/core/Entity.hpp>\n"),
             ("sim/w.hpp", '#include "cyclonedds/formsim.h"\n'),
             ("messaging/v.hpp", '#include "sim/node.hpp"\n')]
    ok_cases = [("vehicle/ok.hpp", '#include "environment/time.hpp"\n#include <Eigen/Dense>\n'),
                ("messaging/fastdds/ok.hpp", '#include "fastdds/formsim.h"\n')]
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for rel, text in cases + ok_cases:
            os.makedirs(os.path.dirname(os.path.join(tmp, rel)), exist_ok=True)
            with open(os.path.join(tmp, rel), "w", encoding="utf-8") as f:
                f.write(text)
        for rel, _ in cases:
            if not check_file(tmp, rel):
                print(f"self-test FAIL: {rel} was not reported")
                failed += 1
        for rel, _ in ok_cases:
            if check_file(tmp, rel):
                print(f"self-test FAIL: {rel} was reported: {check_file(tmp, rel)}")
                failed += 1
    print(f"include check self-test: {len(cases)} planted violations, {len(ok_cases)} allowed files, "
          f"{failed} wrong")
    return 1 if failed else 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    count, problems = check_tree(argv[1])
    for p in problems:
        print(p)
    print(f"include check: {count} files, {len(problems)} upward or foreign includes")
    if count == 0:
        print("FAIL no files found (wrong ROOT?)")
        return 1
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
