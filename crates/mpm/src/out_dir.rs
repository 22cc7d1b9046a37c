//! A `--out DIR` folder, used again and again: mpm lists every file it writes
//! there in [`MANIFEST`], and the next run into the folder removes the files
//! the earlier list names that it does not write again (the charts of a pair
//! no longer diagnosed, a `baseline-ds.csv` without `--baseline`), so that no
//! earlier run's file stands beside a new report as if it were part of it.
//!
//! Only files a manifest names are ever removed, never another: a user's own
//! files in the folder stay. A manifest entry is a plain file name (no folder,
//! no `..`), and only a regular file of that name is removed (not a folder, not
//! a symbolic link). A file named like the manifest that mpm did not write (its
//! first line is not [`MARK`]) stops the run instead of being replaced. A run
//! that fails midway removes nothing and lists what it wrote beside the earlier
//! list, so the next run still knows every file mpm wrote.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::error::BadInput;
use crate::output::{to_file, write_atomically};

/// The list of files mpm wrote into a `--out` folder.
pub const MANIFEST: &str = "mpm-manifest.txt";

/// The first line of every manifest.
pub const MARK: &str = "# mpm-manifest: the files mpm wrote into this folder; the next mpm run \
                        into it removes those it does not write again, and no other file";

/// A plain file name in the folder itself.
fn plain_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && name != MANIFEST
        && !name.contains(['/', '\\', '\0'])
}

/// An output folder and the files written into it (see the module doc).
pub struct OutDir {
    dir: PathBuf,
    /// The files the earlier run's manifest lists.
    earlier: Vec<String>,
    /// The files written by this run, in order.
    written: Vec<String>,
    finished: bool,
}

impl OutDir {
    /// Creates `dir` if needed and reads its manifest, if it has one.
    pub fn open(dir: &Path) -> Result<Self> {
        fs::create_dir_all(dir).map_err(|err| {
            BadInput::new(format!("{}: cannot create directory: {err}", dir.display()))
        })?;
        let path = dir.join(MANIFEST);
        let earlier = match fs::read_to_string(&path) {
            Ok(text) => {
                let mut lines = text.lines();
                if lines.next() != Some(MARK) {
                    return Err(BadInput::new(format!(
                        "{}: not a list mpm wrote (its first line is not mpm's); mpm keeps \
                         its list of written files there: move the file, or choose another \
                         --out folder",
                        path.display()
                    ))
                    .into());
                }
                lines
                    .filter(|line| plain_name(line))
                    .map(str::to_owned)
                    .collect()
            }
            Err(err) if err.kind() == io::ErrorKind::NotFound => Vec::new(),
            Err(err) => {
                return Err(
                    BadInput::new(format!("{}: cannot read: {err}", path.display())).into(),
                );
            }
        };
        Ok(Self {
            dir: dir.to_path_buf(),
            earlier,
            written: Vec::new(),
            finished: false,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes the file `name` in the folder atomically ([`to_file`]) and lists it.
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> Result<()>,
    ) -> Result<()> {
        to_file(&self.dir.join(name), write)?;
        self.wrote(name);
        Ok(())
    }

    /// Lists `name` as written into the folder (by a writer of its own).
    pub fn wrote(&mut self, name: &str) {
        if !self.written.iter().any(|w| w == name) {
            self.written.push(name.to_owned());
        }
    }

    /// The files written so far and `also` (those about to be written).
    pub fn files(&self, also: &[&str]) -> Vec<String> {
        let mut files = self.written.clone();
        files.extend(
            also.iter()
                .filter(|a| !self.written.iter().any(|w| w == *a))
                .map(|a| (*a).to_owned()),
        );
        files
    }

    /// Removes the files the earlier manifest lists that are neither written
    /// nor in `also`; returns those removed (a listed file already gone is
    /// not). Only regular files are removed.
    pub fn remove_earlier(&mut self, also: &[&str]) -> Result<Vec<String>> {
        let keep = self.files(also);
        let mut removed = Vec::new();
        for name in &self.earlier {
            if keep.contains(name) {
                continue;
            }
            let path = self.dir.join(name);
            match fs::symlink_metadata(&path) {
                Ok(meta) if meta.is_file() => {
                    fs::remove_file(&path).map_err(|err| {
                        BadInput::new(format!(
                            "{}: cannot remove this file of an earlier run (listed in {MANIFEST}): {err}",
                            path.display()
                        ))
                    })?;
                    removed.push(name.clone());
                }
                _ => {}
            }
        }
        self.earlier.retain(|name| !removed.contains(name));
        Ok(removed)
    }

    /// Writes the manifest of this run's files; the earlier run's files not
    /// removed by [`Self::remove_earlier`] stay listed.
    pub fn finish(mut self) -> Result<()> {
        self.finished = true;
        self.write_manifest()
    }

    fn write_manifest(&self) -> Result<()> {
        let mut text = format!("{MARK}\n");
        for name in self.files(&[]).iter().chain(&self.earlier) {
            if !text.lines().any(|line| line == name) {
                text.push_str(name);
                text.push('\n');
            }
        }
        write_atomically(&self.dir.join(MANIFEST), text.as_bytes())
    }
}

impl Drop for OutDir {
    /// A run that failed midway: its files are listed beside the earlier ones.
    fn drop(&mut self) {
        if !self.finished && !self.written.is_empty() {
            let _ = self.write_manifest();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{MANIFEST, MARK, OutDir, plain_name};
    use std::fs;

    #[test]
    fn only_plain_names_in_the_folder_are_listed() {
        assert!(plain_name("G21-y2-u1-variance.svg"));
        for name in ["", ".", "..", "../x", "a/b", "a\\b", MANIFEST] {
            assert!(!plain_name(name), "{name}");
        }
    }

    #[test]
    fn a_second_run_removes_only_the_files_of_the_first_it_does_not_write() {
        let dir = tempfile::tempdir().unwrap();
        let mut first = OutDir::open(dir.path()).unwrap();
        for name in ["a.svg", "b.svg", "report.json"] {
            first.write(name, |out| Ok(out.write_all(b"1")?)).unwrap();
        }
        first.finish().unwrap();
        fs::write(dir.path().join("mine.txt"), "user").unwrap();
        let mut second = OutDir::open(dir.path()).unwrap();
        second
            .write("a.svg", |out| Ok(out.write_all(b"2")?))
            .unwrap();
        let removed = second.remove_earlier(&["report.json"]).unwrap();
        assert_eq!(removed, ["b.svg"]);
        assert_eq!(second.files(&["report.json"]), ["a.svg", "report.json"]);
        second.finish().unwrap();
        assert!(!dir.path().join("b.svg").exists());
        assert!(dir.path().join("mine.txt").exists());
        let manifest = fs::read_to_string(dir.path().join(MANIFEST)).unwrap();
        assert_eq!(manifest, format!("{MARK}\na.svg\nreport.json\n"));
    }

    #[test]
    fn a_forged_or_foreign_manifest_removes_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let outside = tempfile::tempdir().unwrap();
        fs::write(outside.path().join("x"), "keep").unwrap();
        fs::create_dir(dir.path().join("sub")).unwrap();
        let forged = format!(
            "{MARK}\n../{}/x\n{}\nsub\n{MANIFEST}\n",
            outside.path().file_name().unwrap().to_str().unwrap(),
            outside.path().join("x").display()
        );
        fs::write(dir.path().join(MANIFEST), forged).unwrap();
        let mut out = OutDir::open(dir.path()).unwrap();
        assert_eq!(out.remove_earlier(&[]).unwrap(), Vec::<String>::new());
        assert!(outside.path().join("x").exists() && dir.path().join("sub").is_dir());
        // A file of that name mpm did not write stops the run and stays.
        fs::write(dir.path().join(MANIFEST), "my notes\n").unwrap();
        let err = OutDir::open(dir.path()).err().unwrap();
        assert!(err.to_string().contains("not a list mpm wrote"), "{err}");
        assert_eq!(
            fs::read_to_string(dir.path().join(MANIFEST)).unwrap(),
            "my notes\n"
        );
    }

    #[test]
    fn a_run_that_fails_midway_keeps_every_file_listed() {
        let dir = tempfile::tempdir().unwrap();
        let mut first = OutDir::open(dir.path()).unwrap();
        first
            .write("old.svg", |out| Ok(out.write_all(b"1")?))
            .unwrap();
        first.finish().unwrap();
        let mut second = OutDir::open(dir.path()).unwrap();
        second
            .write("new.svg", |out| Ok(out.write_all(b"2")?))
            .unwrap();
        drop(second);
        let manifest = fs::read_to_string(dir.path().join(MANIFEST)).unwrap();
        assert_eq!(manifest, format!("{MARK}\nnew.svg\nold.svg\n"));
        assert!(dir.path().join("old.svg").exists());
    }
}
