#!/usr/bin/env python3
"""Checks that every dependency of package.xml maps to Debian packages that are installed.

Reads package.xml and scripts/dependencies.tsv (the one table install_deps.sh installs from).
Prints one line per problem and exits 1 when there is any:
  - a <depend>/<build_depend>/<buildtool_depend>/<exec_depend>/<test_depend> with no row,
  - a mapped Debian package that dpkg does not report as installed.
Usage: check_deps.py [PACKAGE_XML [TABLE]]   (defaults: the repository's own files)
"""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEPEND_TAGS = ("depend", "build_depend", "buildtool_depend", "exec_depend", "test_depend",
               "build_export_depend", "buildtool_export_depend", "run_depend", "doc_depend")


def read_table(path):
    """Returns {key: [debian packages]}; raises ValueError on a malformed row."""
    table = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = line.split("\t")
            if len(parts) != 2 or not parts[0].strip() or not parts[1].split():
                raise ValueError("%s:%d: expected 'key<TAB>debian packages'" % (path, number))
            key = parts[0].strip()
            if key in table:
                raise ValueError("%s:%d: key %s appears twice" % (path, number, key))
            table[key] = parts[1].split()
    return table


def read_dependencies(path):
    """Returns [(tag, key)] of package.xml in file order."""
    root = ET.parse(path).getroot()
    return [(el.tag, (el.text or "").strip()) for el in root if el.tag in DEPEND_TAGS]


def installed(packages):
    """Returns the subset of @p packages that dpkg reports as 'install ok installed'."""
    out = subprocess.run(["dpkg-query", "-W", "-f=${Package} ${Status}\\n"] + list(packages),
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    return {line.split()[0].split(":")[0] for line in out.splitlines()
            if line.endswith("install ok installed")}


def problems(package_xml, table_path):
    table = read_table(table_path)
    found = []
    for tag, key in read_dependencies(package_xml):
        if key not in table:
            found.append("<%s>%s</%s> of %s has no row in %s" % (tag, key, tag, package_xml, table_path))
    wanted = sorted({p for packages in table.values() for p in packages})
    have = installed(wanted)
    for key, packages in table.items():
        for p in packages:
            if p not in have:
                found.append("%s: Debian package %s is not installed (scripts/install_deps.sh installs it)"
                             % (key, p))
    return found


def main(argv):
    package_xml = argv[1] if len(argv) > 1 else os.path.join(ROOT, "package.xml")
    table_path = argv[2] if len(argv) > 2 else os.path.join(ROOT, "scripts", "dependencies.tsv")
    try:
        found = problems(package_xml, table_path)
    except (OSError, ValueError, ET.ParseError) as e:
        print("check_deps: %s" % e, file=sys.stderr)
        return 2
    for line in found:
        print("check_deps: " + line, file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
