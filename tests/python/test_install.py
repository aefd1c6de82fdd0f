"""cmake --install puts a working package under the prefix, in the interpreter's dist-packages
(or site-packages), needing nothing of the build tree."""
import os
import subprocess
import sys

from conftest import BUILD, SOURCE


def test_the_installed_package_imports_and_analyses_a_run(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix), "--component", "python"], check=True,
                   capture_output=True)
    site = prefix / os.environ.get("GS_PYTHON_INSTALL_DIR", "")
    assert (site / "granular_solids" / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import granular_solids as gs, sys; "
            "assert gs.__file__.startswith(sys.argv[1]), gs.__file__; "
            "print(gs.analyze(sys.argv[2])['run.grains'].value)")
    p = subprocess.run([sys.executable, "-c", code, str(site), str(SOURCE / "tests/data/format-1/run")], env=env,
                       capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "200.0"
