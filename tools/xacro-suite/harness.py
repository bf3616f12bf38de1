"""Runs Python xacro 2.1.1's own test_xacro.py against `urdf-tool xacro`.

Only the processing step is replaced: TestXacroBase.quick_xacro writes the
source to a file in the test folder (or takes the file it was given), runs
`$URDF_TOOL xacro FILE --package-path .. ARGS`, and parses its output (the
CLI's banner comment dropped, as process_doc writes none); a non-zero exit
raises XacroException with our stderr, which goes to sys.stderr for the
tests that read it. run_xacro runs the same command line. Run from the
sdist's test/ folder (run.sh does). Prints a line `ran N failures F errors
E skipped S`, then `FAIL name | last line` for each failure or error.
"""
import os
import subprocess
import sys
import tempfile
import unittest
import xml.dom.minidom

sys.path.insert(0, os.getcwd())
import xacro  # noqa: E402
import test_xacro as T  # noqa: E402

TOOL = os.environ["URDF_TOOL"]

def quick_xacro(self, src, cli=None, **kwargs):
    text = src.read() if hasattr(src, "read") else src
    name = getattr(src, "name", None)
    args = list(cli or [])
    for k, v in (kwargs.get("mappings") or {}).items():
        args.append("%s:=%s" % (k, v))
    if name:
        path = name
        top = None
    else:
        fd, path = tempfile.mkstemp(suffix=".xacro", dir=".")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        top = path
    try:
        p = subprocess.run([TOOL, "xacro", path, "--package-path", ".."] + args, capture_output=True, text=True)
    finally:
        if top:
            os.unlink(top)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        raise xacro.XacroException(p.stderr)
    doc = xml.dom.minidom.parseString(p.stdout)
    # The CLI's banner comment is the command's, not process_doc's.
    while doc.firstChild is not None and doc.firstChild.nodeType == doc.COMMENT_NODE:
        doc.removeChild(doc.firstChild)
    return doc

def run_xacro(self, input_path, *args):
    subprocess.call([TOOL, "xacro", input_path] + list(args))

T.TestXacroBase.quick_xacro = quick_xacro
T.TestXacroBase.run_xacro = run_xacro

if __name__ == "__main__":
    loader = unittest.TestLoader()
    suite = unittest.TestSuite()
    for cls in (T.TestXacroCommentsIgnored, T.TestXacro):
        suite.addTests(loader.loadTestsFromTestCase(cls))
    r = unittest.TextTestRunner(verbosity=1, stream=open(os.devnull, "w")).run(suite)
    print("ran", r.testsRun, "failures", len(r.failures), "errors", len(r.errors), "skipped", len(r.skipped))
    for t, tb in r.failures + r.errors:
        print("FAIL", t.id().split(".")[-1], "|", tb.strip().splitlines()[-1][:200])
    sys.exit(0)
