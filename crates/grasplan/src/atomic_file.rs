//! Writing a file so that readers see the old file or the whole new one, never a part: the
//! bytes go to a temporary file in the same folder, which then replaces the target by a
//! rename. Used for reports and the decomposition cache ([`write()`]) and for figures
//! ([`write_regenerable`], which removes the old file just before the rename).

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically. A path without a file name is an
/// [`std::io::ErrorKind::InvalidInput`] error; on any failure the temporary file is removed
/// and `path` is left as it was.
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_with(path, bytes, false)
}

/// Like [`write()`], for files that can be made again (figures): once the new bytes are
/// written in full, an existing `path` is removed before the rename, so that no rename
/// replaces a file. (ext4 starts writing back a file that a rename replaces, its guard
/// against empty files after a crash; for the 22 files of `--figures` into an existing
/// folder that costs about 5 ms.) Readers see the old file, then no file for a moment, then
/// the whole new one; never a part of one.
pub fn write_regenerable(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_with(path, bytes, true)
}

/// Removes the file `path` if it exists (a missing file is not an error).
pub fn remove_if_present(path: &Path) -> std::io::Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

fn write_with(path: &Path, bytes: &[u8], remove_first: bool) -> std::io::Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"))?;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        drop(f);
        if remove_first {
            remove_if_present(path)?;
        }
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    #[test]
    fn replaces_the_file_and_leaves_no_temporary_behind() {
        for (k, write) in [super::write, super::write_regenerable]
            .into_iter()
            .enumerate()
        {
            let dir =
                std::env::temp_dir().join(format!("grasplan-atomic-{}-{k}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join("a.txt");
            write(&path, b"old").unwrap();
            write(&path, b"new").unwrap();
            assert_eq!(std::fs::read(&path).unwrap(), b"new");
            let names: Vec<_> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
            // A folder that does not exist: an error, nothing written.
            assert!(write(&dir.join("missing").join("b.txt"), b"x").is_err());
            // A folder where the file should be: an error, the folder left as it was.
            std::fs::create_dir(dir.join("c")).unwrap();
            assert!(write(&dir.join("c"), b"x").is_err());
            assert!(dir.join("c").is_dir());
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}
