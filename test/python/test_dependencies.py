"""Every package.xml dependency maps to installed Debian packages (scripts/dependencies.tsv)."""
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import check_deps  # noqa: E402

PACKAGE_XML = os.path.join(ROOT, "package.xml")
TABLE = os.path.join(ROOT, "scripts", "dependencies.tsv")


def test_every_dependency_is_mapped_and_installed():
    assert check_deps.problems(PACKAGE_XML, TABLE) == []


def test_the_table_covers_the_tools_the_issue_named():
    packages = {p for ps in check_deps.read_table(TABLE).values() for p in ps}
    for needed in ("rviz", "rosbash", "xvfb", "python3-dynamic-reconfigure", "pybind11-dev",
                   "libmujoco-dev", "python3-numpy", "python3-pytest"):
        assert needed in packages


def test_an_unmapped_dependency_is_reported(tmp_path):
    xml = tmp_path / "package.xml"
    xml.write_text(open(PACKAGE_XML).read().replace(
        "</package>", "  <exec_depend>no_such_ros_package</exec_depend>\n</package>"))
    found = check_deps.problems(str(xml), TABLE)
    assert len(found) == 1 and "no_such_ros_package" in found[0] and "no row" in found[0]


def test_a_mapped_package_that_is_not_installed_is_reported(tmp_path):
    table = tmp_path / "dependencies.tsv"
    table.write_text(open(TABLE).read().replace(
        "rviz\trviz", "rviz\trviz haf-grasp-not-a-debian-package"))
    found = check_deps.problems(PACKAGE_XML, str(table))
    assert len(found) == 1 and "haf-grasp-not-a-debian-package is not installed" in found[0]


def test_a_malformed_row_is_refused(tmp_path):
    table = tmp_path / "dependencies.tsv"
    table.write_text("rviz rviz\n")  # a space, not a tab
    result = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "check_deps.py"),
                             PACKAGE_XML, str(table)], stderr=subprocess.PIPE, text=True)
    assert result.returncode == 2 and "dependencies.tsv:1" in result.stderr


def test_install_deps_installs_from_the_same_table(tmp_path):
    # A copy of the script beside a table of installed packages only: nothing to do, exit 0.
    shutil.copy(os.path.join(ROOT, "scripts", "install_deps.sh"), tmp_path)
    (tmp_path / "dependencies.tsv").write_text("# comment\n@x\tdpkg coreutils\n")
    ok = subprocess.run(["bash", str(tmp_path / "install_deps.sh")], stdout=subprocess.PIPE,
                        stderr=subprocess.STDOUT, text=True)
    assert ok.returncode == 0 and ok.stdout == ""
    # An empty table is an error, not a silent success.
    (tmp_path / "dependencies.tsv").write_text("# nothing\n")
    empty = subprocess.run(["bash", str(tmp_path / "install_deps.sh")], stderr=subprocess.PIPE, text=True)
    assert empty.returncode == 1 and "no packages" in empty.stderr
