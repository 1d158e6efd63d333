//! Whose a temporary output is, and the removal of those whose run was killed.
//!
//! Every temporary file or folder a run makes carries the run's *mark* in its name
//! (`.exsets-<mark>-…` for files, `.<label>.exsets-<mark>-…` for folders): its process id,
//! the process's start time, its PID namespace and the machine's boot. A run that is killed
//! (SIGKILL, a power cut) cannot remove its own; the next run that writes into the same
//! folder does ([`sweep`]), but only what it can prove dead:
//! - a mark of this boot and of this PID namespace (a folder shared with a container or
//!   another machine holds marks this run cannot judge, and keeps them);
//! - whose process is gone, or is another process by now (its start time differs);
//! - owned by this run's user, and of the kind the name says (a file, or a folder that is no
//!   link).
//!
//! Where the system does not tell (no `/proc`, another system than Linux), names carry the
//! process id alone and nothing is swept.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// What a temporary name starts with, before the mark.
pub(crate) const FILE_PREFIX: &str = ".exsets-";
/// The suffix of a staged output.
pub(crate) const TEMP_SUFFIX: &str = ".tmp";
/// The suffix of the file a commit keeps aside while it replaces it.
pub(crate) const BACKUP_SUFFIX: &str = ".bak";

/// A run's identity, as its names carry it.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Owner {
    pid: u32,
    /// Clock ticks after boot at which the process started (`/proc/<pid>/stat`, field 22).
    start: u64,
    /// The inode of `/proc/self/ns/pid`.
    namespace: u64,
    /// The first 8 hex digits of `/proc/sys/kernel/random/boot_id`.
    boot: String,
}

impl Owner {
    fn mark(&self) -> String {
        format!(
            "p{}s{}n{}b{}",
            self.pid, self.start, self.namespace, self.boot
        )
    }

    /// The owner a mark names: `p<digits>s<digits>n<digits>b<8 hex digits>`, and nothing
    /// else.
    fn parse(mark: &str) -> Option<Self> {
        let rest = mark.strip_prefix('p')?;
        let (pid, rest) = rest.split_once('s')?;
        let (start, rest) = rest.split_once('n')?;
        let (namespace, boot) = rest.split_once('b')?;
        let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
        let hex = boot.len() == 8 && boot.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'));
        if !(digits(pid) && digits(start) && digits(namespace) && hex) {
            return None;
        }
        Some(Self {
            pid: pid.parse().ok()?,
            start: start.parse().ok()?,
            namespace: namespace.parse().ok()?,
            boot: boot.to_owned(),
        })
    }

    /// This process, where the system tells.
    #[cfg(target_os = "linux")]
    fn this_process() -> Option<Self> {
        use std::os::unix::fs::MetadataExt as _;
        let pid = std::process::id();
        let boot = std::fs::read_to_string("/proc/sys/kernel/random/boot_id").ok()?;
        let boot: String = boot.trim().chars().take(8).collect();
        Some(Self {
            pid,
            start: start_time(pid)?,
            namespace: std::fs::metadata("/proc/self/ns/pid").ok()?.ino(),
            boot,
        })
        .filter(|o| o.boot.len() == 8 && Self::parse(&o.mark()).is_some())
    }

    #[cfg(not(target_os = "linux"))]
    fn this_process() -> Option<Self> {
        None
    }

    /// Whether this owner's run is over, as far as `me` can tell: `false` where it cannot.
    #[cfg(target_os = "linux")]
    fn is_dead(&self, me: &Self) -> bool {
        if self.boot != me.boot || self.namespace != me.namespace {
            return false;
        }
        if self.pid == me.pid {
            // An earlier process that had this run's id.
            return self.start != me.start;
        }
        match start_time(self.pid) {
            // Another process has the id by now.
            Some(start) => start != self.start,
            // Gone, and not merely unreadable.
            None => std::fs::symlink_metadata(format!("/proc/{}", self.pid)).is_err(),
        }
    }

    #[cfg(not(target_os = "linux"))]
    fn is_dead(&self, _me: &Self) -> bool {
        false
    }
}

/// The start time of process `pid`, from field 22 of its `/proc/<pid>/stat` (after the
/// command name, which may hold spaces and parentheses).
#[cfg(target_os = "linux")]
fn start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let after_name = &stat[stat.rfind(')')? + 1..];
    // Fields 3… follow the name: the start time is the 20th of them.
    after_name.split_whitespace().nth(19)?.parse().ok()
}

/// This run's identity, read once.
fn me() -> Option<&'static Owner> {
    static ME: OnceLock<Option<Owner>> = OnceLock::new();
    ME.get_or_init(Owner::this_process).as_ref()
}

/// This run's mark, for the names of its temporary files and folders.
pub(crate) fn mark() -> &'static str {
    static MARK: OnceLock<String> = OnceLock::new();
    MARK.get_or_init(|| me().map_or_else(|| format!("p{}", std::process::id()), Owner::mark))
}

/// The prefix of this run's temporary files.
pub(crate) fn file_prefix() -> String {
    format!("{FILE_PREFIX}{}-", mark())
}

/// The prefix of this run's temporary folder labelled `label` (`.label.exsets-<mark>-`).
pub(crate) fn folder_prefix(label: &str) -> String {
    format!(".{label}{FILE_PREFIX}{}-", mark())
}

/// What a leftover of a dead run is.
#[derive(Debug, PartialEq, Eq)]
enum Kind {
    File,
    Folder,
}

/// The owner and kind a directory entry's name claims: `.exsets-<mark>-….tmp|.bak` (a file)
/// or `.<label>.exsets-<mark>-…` (a folder); `None` for every other name.
fn claimed(name: &str) -> Option<(Owner, Kind)> {
    let (kind, rest) = if let Some(rest) = name.strip_prefix(FILE_PREFIX) {
        if !(name.ends_with(TEMP_SUFFIX) || name.ends_with(BACKUP_SUFFIX)) {
            return None;
        }
        (Kind::File, rest)
    } else {
        let label_end = name.strip_prefix('.')?.find(FILE_PREFIX)? + 1;
        (Kind::Folder, &name[label_end + FILE_PREFIX.len()..])
    };
    let (mark, _) = rest.split_once('-')?;
    Some((Owner::parse(mark)?, kind))
}

/// Removes, once per folder and run, the temporary files and folders in `dir` that a dead run
/// of exsets left (see the [module](self)). Errors are ignored: a leftover that cannot be
/// removed stays, as it would have without the sweep.
pub(crate) fn sweep(dir: &Path) {
    static SWEPT: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);
    let Some(me) = me() else { return };
    let key = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    {
        let mut swept = SWEPT
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if !swept.get_or_insert_with(HashSet::new).insert(key) {
            return;
        }
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some((owner, kind)) = name.to_str().and_then(claimed) else {
            continue;
        };
        let Ok(meta) = entry.metadata() else { continue };
        let fits = match kind {
            Kind::File => meta.file_type().is_file(),
            Kind::Folder => meta.file_type().is_dir(),
        };
        if fits && owned_by_me(&meta) && owner.is_dead(me) {
            let path = entry.path();
            let _ = match kind {
                Kind::File => std::fs::remove_file(&path),
                // Does not follow links inside it.
                Kind::Folder => std::fs::remove_dir_all(&path),
            };
        }
    }
}

#[cfg(unix)]
fn owned_by_me(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt as _;
    meta.uid() == rustix::process::geteuid().as_raw()
}

#[cfg(not(unix))]
fn owned_by_me(_meta: &std::fs::Metadata) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_round_trip_and_nothing_else_parses() {
        let o = Owner {
            pid: 12,
            start: 345,
            namespace: 4_026_531_836,
            boot: "0a1b2c3d".into(),
        };
        assert_eq!(Owner::parse(&o.mark()), Some(o.clone()));
        for bad in [
            "p12s345n4026531836b0a1b2c3",
            "p12s345n4026531836b0A1B2C3D",
            "p12s345n4026531836b0a1b2c3d9",
            "p12s34xn4026531836b0a1b2c3d",
            "ps345n1b0a1b2c3d",
            "p12",
            "",
        ] {
            assert_eq!(Owner::parse(bad), None, "{bad}");
        }
        let m = o.mark();
        assert_eq!(
            claimed(&format!(".exsets-{m}-Ab12.tmp")),
            Some((o.clone(), Kind::File))
        );
        assert_eq!(
            claimed(&format!(".exsets-{m}-7.bak")),
            Some((o.clone(), Kind::File))
        );
        assert_eq!(
            claimed(&format!(".k_images.exsets-{m}-Xy")),
            Some((o.clone(), Kind::Folder))
        );
        assert_eq!(claimed(&format!(".exsets-{m}-Ab12.json")), None);
        assert_eq!(claimed(&format!("k_images.exsets-{m}-Xy")), None);
        assert_eq!(claimed(".exsets-abc.tmp"), None);
        assert_eq!(claimed(".exsets-p1.tmp"), None);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn this_process_is_alive_and_a_finished_one_is_dead() {
        let me = me().expect("/proc tells this process's identity");
        assert!(!me.is_dead(me));
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        let gone = Owner { pid, ..me.clone() };
        assert!(gone.is_dead(me));
        // Another process with this run's pid than the one that made the mark.
        let reused = Owner {
            start: me.start + 1,
            ..me.clone()
        };
        assert!(reused.is_dead(me));
        // Marks of another namespace or boot are not judged.
        let elsewhere = Owner {
            namespace: me.namespace + 1,
            ..gone.clone()
        };
        assert!(!elsewhere.is_dead(me));
        let other_boot = Owner {
            boot: if me.boot == "ffffffff" {
                "00000000"
            } else {
                "ffffffff"
            }
            .into(),
            ..gone
        };
        assert!(!other_boot.is_dead(me));
    }

    /// The sweep removes a dead run's files and folders, and nothing else: not a live run's,
    /// not a link, not a name of the wrong kind, not another namespace's.
    #[cfg(target_os = "linux")]
    #[test]
    fn the_sweep_removes_only_dead_runs_leftovers() {
        let me = me().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = Owner {
            pid: child.id(),
            ..me.clone()
        };
        child.wait().unwrap();
        let elsewhere = Owner {
            namespace: me.namespace + 1,
            ..dead.clone()
        };
        let (dead, live, elsewhere) = (dead.mark(), me.mark(), elsewhere.mark());
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let file = |name: &str| std::fs::write(d.join(name), b"x").unwrap();
        file(&format!(".exsets-{dead}-a.tmp"));
        file(&format!(".exsets-{dead}-3.bak"));
        std::fs::create_dir_all(d.join(format!(".k_images.exsets-{dead}-b/sub"))).unwrap();
        file(&format!(".k_images.exsets-{dead}-b/sub/000001.png"));
        let kept = [
            format!(".exsets-{live}-c.tmp"),
            format!(".exsets-{elsewhere}-d.tmp"),
            format!(".exsets-{dead}-e.json"),
            ".exsets-notes.tmp".to_owned(),
        ];
        for name in &kept {
            file(name);
        }
        // A folder under a file's name, and a link under a folder's.
        std::fs::create_dir(d.join(format!(".exsets-{dead}-f.tmp"))).unwrap();
        std::fs::create_dir(d.join("target")).unwrap();
        std::os::unix::fs::symlink(d.join("target"), d.join(format!(".k.exsets-{dead}-g")))
            .unwrap();
        sweep(d);
        let mut left: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let mut expected: Vec<String> = kept.to_vec();
        expected.extend([
            format!(".exsets-{dead}-f.tmp"),
            format!(".k.exsets-{dead}-g"),
            "target".to_owned(),
        ]);
        expected.sort();
        assert_eq!(left, expected);
    }
}
