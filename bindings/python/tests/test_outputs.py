"""marschner._outputs, the one helper every Python writer goes through, against
the rule of the C tools (tools/common/output_files.h): outputs compared with the
inputs and each other as files, temporaries beside each output with its
extension and the umask's mode, every output renamed at the end or none, the old
files put back when a rename fails, nothing left behind."""

import os

import pytest

from marschner._outputs import OutputError, OutputFiles, write_outputs


def text_writer(text):
    def write(path):
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    return write


def test_all_outputs_written_together(tmp_path):
    (tmp_path / "a.csv").write_text("old a")
    write_outputs([(tmp_path / "a.csv", text_writer("new a")),
                   (tmp_path / "b.json", text_writer("new b"))])
    assert (tmp_path / "a.csv").read_text() == "new a"
    assert (tmp_path / "b.json").read_text() == "new b"
    assert sorted(os.listdir(tmp_path)) == ["a.csv", "b.json"]


@pytest.mark.parametrize("how", ["same path", "dot dot", "hard link", "symbolic link"])
def test_an_output_that_is_an_input_is_refused(tmp_path, how):
    (tmp_path / "in.json").write_text("input")
    (tmp_path / "sub").mkdir()
    if how == "hard link":
        os.link(tmp_path / "in.json", tmp_path / "out.json")
    if how == "symbolic link":
        os.symlink("in.json", tmp_path / "out.json")
    output = {"same path": tmp_path / "in.json", "dot dot": tmp_path / "sub" / ".." / "in.json",
              "hard link": tmp_path / "out.json", "symbolic link": tmp_path / "out.json"}[how]
    before = sorted(os.listdir(tmp_path))
    with pytest.raises(OutputError, match="is the input --params .*in.json; an output may not "
                                          "overwrite an input"):
        write_outputs([(output, text_writer("oops"))],
                      inputs=[("--params", tmp_path / "in.json")])
    assert (tmp_path / "in.json").read_text() == "input"
    assert sorted(os.listdir(tmp_path)) == before


def test_two_outputs_in_one_file_are_refused(tmp_path):
    (tmp_path / "sub").mkdir()
    with pytest.raises(OutputError, match="is also the output"):
        write_outputs([(tmp_path / "x.png", text_writer("1")),
                       (tmp_path / "sub" / ".." / "x.png", text_writer("2"))])
    assert sorted(os.listdir(tmp_path)) == ["sub"]


def test_a_directory_or_a_missing_folder_is_refused(tmp_path):
    (tmp_path / "d.png").mkdir()
    with pytest.raises(OutputError, match="is a directory"):
        write_outputs([(tmp_path / "d.png", text_writer("x"))])
    with pytest.raises(FileNotFoundError, match="its folder .* does not exist"):
        write_outputs([(tmp_path / "missing" / "x.png", text_writer("x"))])
    assert sorted(os.listdir(tmp_path)) == ["d.png"]


def test_temporaries_sit_beside_their_output_with_its_extension(tmp_path):
    seen = []

    def write(path):
        seen.append(path)
        text_writer("x")(path)

    old = os.umask(0o022)
    try:
        write_outputs([(tmp_path / "image.exr", write)])
    finally:
        os.umask(old)
    folder, name = os.path.split(seen[0])
    assert folder == str(tmp_path) and name.startswith("image.tmp-") and name.endswith(".exr")
    assert (tmp_path / "image.exr").stat().st_mode & 0o777 == 0o644


def test_a_failed_write_leaves_every_old_file(tmp_path):
    (tmp_path / "a.png").write_text("old a")

    def fails(path):
        text_writer("half")(path)
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_outputs([(tmp_path / "a.png", text_writer("new a")), (tmp_path / "b.exr", fails)])
    assert (tmp_path / "a.png").read_text() == "old a"
    assert sorted(os.listdir(tmp_path)) == ["a.png"]


def test_a_failed_rename_puts_back_the_files_already_replaced(tmp_path):
    # Both written; then the second output's place turns into a folder, so its
    # rename fails after the first output was replaced: the first must come back.
    (tmp_path / "a.png").write_text("old a")
    with OutputFiles([tmp_path / "a.png", tmp_path / "b.exr"]) as files:
        text_writer("new a")(files.temporary(tmp_path / "a.png"))
        text_writer("new b")(files.temporary(tmp_path / "b.exr"))
        (tmp_path / "b.exr").mkdir()
        with pytest.raises(OutputError, match="b.exr: is a directory"):
            files.commit()
    assert (tmp_path / "a.png").read_text() == "old a"
    assert sorted(os.listdir(tmp_path)) == ["a.png", "b.exr"]
    assert not os.listdir(tmp_path / "b.exr")


def test_leaving_without_commit_removes_the_temporaries(tmp_path):
    with OutputFiles([tmp_path / "a.png"]) as files:
        assert os.path.exists(files.temporary(tmp_path / "a.png"))
    assert os.listdir(tmp_path) == []
