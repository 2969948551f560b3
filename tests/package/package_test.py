"""The Debian packages, unpacked (dpkg-deb -x) into a temporary root and run from there:
their control fields, their files, the tool on the home example, chop serve from the
shipped configuration with a clean stop on SIGTERM, the Python module, the man pages, and
the service unit under systemd-analyze verify. Nothing is installed on the machine."""
import glob
import http.client
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

PACKAGES = os.environ["CHOP_PACKAGES_DIR"]
BUILD_TOOL = os.environ["CHOP_TOOL"]
SOURCE = os.environ["CHOP_SOURCE_DIR"]
VERSION = os.environ["CHOP_VERSION"]
WITH_PYTHON = os.environ.get("CHOP_WITH_PYTHON") == "ON"
WITH_ROS = os.environ.get("CHOP_WITH_ROS") == "ON"
DEBIAN_PYTHON = "/usr/bin/python3"  # the Python the module is built for and packaged for


def skip_or_fail(why):
    """A missing prerequisite: a skip, but a failure under CI=true (every one is installed there)."""
    if os.environ.get("CI") == "true":
        raise AssertionError("a skip fails under CI=true; skipped because: " + why)
    raise unittest.SkipTest(why)


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def deb_of(name):
    found = glob.glob(os.path.join(PACKAGES, f"{name}_*.deb"))
    assert len(found) == 1, f"expected one {name} package in {PACKAGES}, found {found}"
    return found[0]


def field(deb, name):
    return run(["dpkg-deb", "-f", deb, name], check=True).stdout.strip()


def package_names():
    names = ["chop", "libchop-dev"]
    if WITH_PYTHON:
        names.append("python3-chop")
    if WITH_ROS:
        names.append("chop-ros")
    return names


class Unpacked:
    """Every package unpacked into one temporary root, as dpkg would lay it out."""
    root = None

    @classmethod
    def get(cls):
        if cls.root is None:
            cls.root = tempfile.mkdtemp(prefix="chop-package-test-")
            for name in package_names():
                run(["dpkg-deb", "-x", deb_of(name), cls.root], check=True)
        return cls.root

    @classmethod
    def cleanup(cls):
        if cls.root:
            shutil.rmtree(cls.root)


def root_path(*parts):
    return os.path.join(Unpacked.get(), *parts)


def chop(*args, **kw):
    """The unpacked chop, which must run on the machine's libraries alone."""
    return run([root_path("usr/bin/chop"), *args], **kw)


def elf_files(name):
    """The ELF programs and libraries that package `name` unpacked into the root."""
    listing = run(["dpkg-deb", "-c", deb_of(name)], check=True).stdout
    found = []
    for line in listing.splitlines():
        path = root_path(line.split()[-1].lstrip("./"))
        if os.path.isfile(path) and not os.path.islink(path):
            with open(path, "rb") as f:
                if f.read(4) == b"\x7fELF":
                    found.append(path)
    return found


def subcommands():
    help_text = chop("--help", check=True).stdout
    listing = help_text.split("\nSubcommands:\n", 1)[1]
    return re.findall(r"^  ([a-z][a-z0-9-]*)", listing, re.M)


class ControlTest(unittest.TestCase):
    def test_each_package_has_the_projects_version(self):
        for name in package_names():
            self.assertEqual(field(deb_of(name), "Version"), VERSION, name)
            self.assertEqual(field(deb_of(name), "Package"), name)

    def test_depends_names_the_package_of_every_library_linked(self):
        # dpkg-shlibdeps's work: each library a program of a package needs (NEEDED) is in
        # a package its Depends names.
        cache = run(["ldconfig", "-p"], check=True).stdout
        needs = {}  # (package, program) -> the libraries' paths on this machine
        for name in package_names():
            for program in elf_files(name):
                for lib in re.findall(r"NEEDED\s+(\S+)", run(["objdump", "-p", program], check=True).stdout):
                    path = re.search(rf"^\s+{re.escape(lib)} \(libc6,x86-64\) => (\S+)", cache, re.M)
                    self.assertIsNotNone(path, f"{program} needs {lib}, which is not installed")
                    needs.setdefault((name, program), []).append(path.group(1))
        # One dpkg -S for all (it reads dpkg's whole database); /lib is a link to /usr/lib,
        # and dpkg knows the path its package unpacked.
        paths = sorted({p for ps in needs.values() for p in ps} | {os.path.realpath(p) for ps in needs.values() for p in ps})
        owner = {}
        for line in run(["dpkg", "-S", *paths]).stdout.splitlines():
            package, path = line.split(": ", 1)
            owner[path] = package.split(":")[0]
        for (name, program), libs in needs.items():
            depends = {d.strip().split(" ")[0] for d in field(deb_of(name), "Depends").split(",") if d.strip()}
            for lib in libs:
                package = owner.get(lib) or owner.get(os.path.realpath(lib))
                self.assertIsNotNone(package, f"no package has {lib}")
                self.assertIn(package, depends, f"{name}: {program} needs {lib} of {package}, which Depends does not name")
        chop_libs = {os.path.basename(p) for (name, _), ps in needs.items() if name == "chop" for p in ps}
        self.assertIn("libtomlplusplus.so.3", chop_libs)  # chop serve --config reads TOML with it

    def test_the_configuration_is_a_conffile(self):
        control = tempfile.mkdtemp(prefix="chop-package-control-")
        try:
            run(["dpkg-deb", "-e", deb_of("chop"), control], check=True)
            with open(os.path.join(control, "conffiles")) as f:
                self.assertEqual(f.read().split(), ["/etc/chop/serve.toml"])
            for script in ("postinst", "prerm", "postrm"):
                self.assertTrue(os.access(os.path.join(control, script), os.X_OK), script)
        finally:
            shutil.rmtree(control)


class FilesTest(unittest.TestCase):
    def contents(self, name):
        listing = run(["dpkg-deb", "-c", deb_of(name)], check=True).stdout
        return {line.split()[-1].lstrip(".") for line in listing.splitlines()}

    def test_chop_holds_the_tool_the_service_the_man_pages_and_the_docs(self):
        files = self.contents("chop")
        expected = {"/usr/bin/chop", "/etc/chop/serve.toml", "/lib/systemd/system/chop-serve.service",
                    "/usr/share/man/man1/chop.1.gz", "/usr/share/doc/chop/copyright", "/usr/share/doc/chop/changelog.gz",
                    "/usr/share/doc/chop/README.md", "/usr/share/doc/chop/docs/serve.md",
                    "/usr/share/doc/chop/examples/home/domain.jshop"}
        expected |= {f"/usr/share/man/man1/chop-{sub}.1.gz" for sub in subcommands()}
        self.assertEqual(expected - files, set())
        self.assertFalse(any(f.startswith("/usr/include") or f.endswith(".a") for f in files), "development files in chop")

    def test_libchop_dev_holds_the_library_headers_and_cmake_package(self):
        files = self.contents("libchop-dev")
        for f in ("/usr/lib/libchop.a", "/usr/include/chop/chop.h", "/usr/include/chop/executive.h",
                  "/usr/lib/cmake/chop/chopConfig.cmake", "/usr/share/doc/libchop-dev/copyright"):
            self.assertIn(f, files)

    def test_python3_chop_holds_the_module_where_debians_python_reads_it(self):
        if not WITH_PYTHON:
            skip_or_fail("the Python module is not built (pybind11-dev, python3-dev)")
        files = self.contents("python3-chop")
        self.assertIn("/usr/lib/python3/dist-packages/chop/__init__.py", files)
        self.assertTrue(any(re.match(r"/usr/lib/python3/dist-packages/chop/_chop\.cpython-.*\.so$", f) for f in files), files)

    def test_chop_ros_holds_the_node_and_the_messages(self):
        if not WITH_ROS:
            skip_or_fail("the ROS node is not built (Debian's ROS 1 packages)")
        files = self.contents("chop-ros")
        for f in ("/usr/lib/chop_ros/chop_ros", "/usr/share/chop_ros/launch/home.launch", "/usr/share/chop_msgs/package.xml",
                  "/usr/lib/python3/dist-packages/chop_msgs/msg/__init__.py"):
            self.assertIn(f, files)


class ToolTest(unittest.TestCase):
    def test_version(self):
        self.assertEqual(chop("--version", check=True).stdout, f"chop {VERSION}\n")

    def test_plans_the_home_example_as_the_build_does(self):
        home = root_path("usr/share/doc/chop/examples/home")
        args = ["plan", f"{home}/domain.jshop", f"{home}/problem.jshop", "--priorities", f"{home}/home.priorities", "--schedule"]
        unpacked = chop(*args, cwd="/")
        self.assertEqual(unpacked.returncode, 0, unpacked.stderr)
        self.assertIn("(!", unpacked.stdout)
        built = run([BUILD_TOOL, *args], cwd="/")
        self.assertEqual(unpacked.stdout, built.stdout)


class ServeTest(unittest.TestCase):
    """chop serve from the shipped /etc/chop/serve.toml, as the unit starts it, with the
    paths it names moved into a temporary folder by flags (which override the file)."""

    def test_serves_from_the_shipped_config_and_stops_cleanly_on_sigterm(self):
        home = root_path("usr/share/doc/chop/examples/home-dynamic")
        work = tempfile.mkdtemp(prefix="chop-package-serve-")
        try:
            journal, token_file = os.path.join(work, "journal.jsonl"), os.path.join(work, "token")
            proc = subprocess.Popen(
                [root_path("usr/bin/chop"), "serve", "--config", root_path("etc/chop/serve.toml"),
                 f"{home}/domain.jshop", f"{home}/problem.jshop", "--priorities", f"{home}/home.priorities",
                 "--durations", f"{home}/home.durations", "--journal", journal, "--token-file", token_file, "--port", "0"],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            try:
                line = proc.stdout.readline()
                m = re.match(r"chop serve: listening on http://127\.0\.0\.1:(\d+)", line)  # listen = "127.0.0.1" from the file
                self.assertIsNotNone(m, line + proc.stderr.read() if not line else line)
                with open(token_file) as f:
                    token = f.read().strip()
                conn = http.client.HTTPConnection("127.0.0.1", int(m.group(1)), timeout=10)
                conn.request("POST", "/requests", body=json.dumps({"task": "(emergency_fall person2)"}),
                             headers={"Authorization": "Bearer " + token, "Content-Type": "application/json"})
                reply = conn.getresponse()
                body = reply.read()
                conn.close()
                self.assertEqual(reply.status, 201, body)
                request_id = json.loads(body)["id"]
            finally:
                proc.send_signal(signal.SIGTERM)
                _, err = proc.communicate(timeout=30)
            self.assertEqual(proc.returncode, 0, err)
            with open(journal, "rb") as f:
                data = f.read()
            self.assertNotIn(b"\0", data, "the journal keeps its spare zeros after a SIGTERM")
            entries = [json.loads(line) for line in data.decode().splitlines()]
            self.assertIn(request_id, [e.get("id") for e in entries if e["op"] == "submit"])
        finally:
            shutil.rmtree(work)


class PythonModuleTest(unittest.TestCase):
    def test_import_chop_from_the_unpacked_root_plans_the_home_example(self):
        if not WITH_PYTHON:
            skip_or_fail("the Python module is not built (pybind11-dev, python3-dev)")
        site = root_path("usr/lib/python3/dist-packages")
        home = root_path("usr/share/doc/chop/examples/home")
        script = ("import chop\n"
                  "s = chop.Session()\n"
                  f"s.load_domain({home + '/domain.jshop'!r})\n"
                  f"s.load_problem({home + '/problem.jshop'!r})\n"
                  "print(chop.__file__)\n"
                  "print(len(s.plan().plans[0].actions))\n")
        env = dict(os.environ, PYTHONPATH=site, PYTHONDONTWRITEBYTECODE="1")
        result = run([DEBIAN_PYTHON, "-c", script], env=env, cwd="/")
        self.assertEqual(result.returncode, 0, result.stderr)
        module_file, actions = result.stdout.split()
        self.assertTrue(module_file.startswith(site + "/chop/"), module_file)
        self.assertGreater(int(actions), 0)


class ManPagesTest(unittest.TestCase):
    def render(self, page):
        """The page as man shows it, without hyphenation, its words one space apart."""
        result = run(["man", "--warnings", "--nh", "--nj", "-E", "UTF-8", "-l", "-Tutf8", root_path("usr/share/man/man1", page)],
                     env=dict(os.environ, LC_ALL="C.UTF-8"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stderr, "", f"{page}: groff's warnings")
        return " ".join(re.sub(r".\x08", "", result.stdout).split())

    def test_every_page_says_what_help_says(self):
        if not shutil.which("man"):
            skip_or_fail("man (man-db) is not installed")
        for sub in [None, *subcommands()]:
            page = "chop.1.gz" if sub is None else f"chop-{sub}.1.gz"
            text = self.render(page)
            help_text = chop(*([] if sub is None else [sub]), "--help", check=True).stdout
            description = " ".join(help_text.splitlines()[0].removeprefix("chop: ").split())
            self.assertIn(description, text, page)
            for option in re.findall(r"--[a-z][a-z0-9-]*", help_text):
                self.assertIn(option, text, f"{page} lacks {option}")


class ServiceUnitTest(unittest.TestCase):
    def test_systemd_analyze_verify_accepts_the_unit(self):
        if not shutil.which("systemd-analyze"):
            skip_or_fail("systemd-analyze (systemd) is not installed")
        with open(root_path("lib/systemd/system/chop-serve.service")) as f:
            unit = f.read()
        start = re.search(r"^ExecStart=(\S+) serve --config (\S+)$", unit, re.M)
        self.assertEqual(start.groups(), ("/usr/bin/chop", "/etc/chop/serve.toml"))
        # verify checks that ExecStart's program exists: the copy points at the unpacked one.
        work = tempfile.mkdtemp(prefix="chop-package-unit-")
        try:
            copy = os.path.join(work, "chop-serve.service")
            with open(copy, "w") as f:
                f.write(unit.replace("ExecStart=/usr/bin/chop", "ExecStart=" + root_path("usr/bin/chop")))
            env = dict(os.environ, MANPATH=root_path("usr/share/man") + ":", SYSTEMD_LOG_LEVEL="notice")
            result = run(["systemd-analyze", "verify", copy], env=env)
            self.assertEqual((result.returncode, result.stdout + result.stderr), (0, ""))
            # systemd's own measure of the hardening: 0 (none exposed) to 10; 1.4 when written.
            security = run(["systemd-analyze", "security", "--offline=yes", copy], env=env)
            level = re.search(r"Overall exposure level for chop-serve\.service: ([0-9.]+)", security.stdout)
            self.assertIsNotNone(level, security.stdout + security.stderr)
            self.assertLessEqual(float(level.group(1)), 2.0, security.stdout)
        finally:
            shutil.rmtree(work)


if __name__ == "__main__":
    try:
        result = unittest.main(exit=False, verbosity=2).result
    finally:
        Unpacked.cleanup()
    ran, bad = result.testsRun, len(result.failures) + len(result.errors)
    print(f"{ran - bad - len(result.skipped)} passed, {bad} failed, {len(result.skipped)} skipped")
    sys.exit(1 if bad else (77 if result.skipped and ran == len(result.skipped) else 0))
