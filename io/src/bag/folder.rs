//! rosbag2 bag folders (`metadata.yaml` beside the storage files) and the SQLite storage
//! (`.db3`), through `rusqlite` (linked to the system's libsqlite3).
//!
//! Of `metadata.yaml` only `storage_identifier` (`sqlite3` or `mcap`) and
//! `relative_file_paths` (the storage files, in order) are read: the topics, counts and
//! times come from the storage files themselves. A `.db3` holds the tables `topics (id,
//! name, type, serialization_format, ...)` and `messages (id, topic_id, timestamp,
//! data)`; messages are read in `timestamp` order (then `id`), as `ros2 bag play`
//! plays them, one row at a time.

use super::{container_err, OnMessage, TopicDef};
use crate::ReadError;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The storage of a rosbag2 folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Folder {
    /// `sqlite3` or `mcap`.
    pub(super) storage: String,
    /// The storage files, in the order `metadata.yaml` lists them.
    pub(super) files: Vec<PathBuf>,
}

/// Reads what footmark needs of the `metadata.yaml` of the bag folder `dir`.
pub(super) fn folder(dir: &Path) -> Result<Folder, ReadError> {
    let meta = dir.join("metadata.yaml");
    let text = std::fs::read_to_string(&meta).map_err(|e| ReadError::io(&meta, e))?;
    let mut storage = None;
    let mut files = Vec::new();
    let mut in_files = false;
    for line in text.lines() {
        let t = line.trim();
        if let Some(v) = t.strip_prefix("storage_identifier:") {
            storage = Some(v.trim().trim_matches(['"', '\'']).to_string());
        }
        if t.starts_with("relative_file_paths:") {
            in_files = true;
            continue;
        }
        if in_files {
            match t.strip_prefix("- ") {
                Some(f) => files.push(dir.join(f.trim().trim_matches(['"', '\'']))),
                None if t.is_empty() => {}
                None => in_files = false,
            }
        }
    }
    let err = |msg: String| super::bag_err(&meta, String::new(), msg);
    let storage = storage.ok_or_else(|| err("no storage_identifier".into()))?;
    if files.is_empty() {
        return Err(err(
            "no relative_file_paths (the bag's storage files)".into()
        ));
    }
    if storage != "sqlite3" && storage != "mcap" {
        return Err(err(format!(
            "storage_identifier '{storage}': footmark reads sqlite3 and mcap storage"
        )));
    }
    Ok(Folder { storage, files })
}

/// Calls `f` on every message of the SQLite storage files `files` of the bag at `path`
/// (named in errors), one file after the other (see [`super::for_each_message`]).
pub(super) fn for_each_sqlite(
    path: &Path,
    files: &[PathBuf],
    f: &mut OnMessage<'_>,
) -> Result<Vec<TopicDef>, ReadError> {
    let mut topics: Vec<TopicDef> = Vec::new();
    let mut by_name: HashMap<String, usize> = HashMap::new();
    let mut last: Option<(String, u64)> = None;
    for file in files {
        let db = rusqlite::Connection::open_with_flags(
            file,
            rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY | rusqlite::OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )
        .map_err(|e| sql(path, &last, file, e))?;
        // the tables rosbag2 makes, with the columns read: named when missing
        for (table, cols) in [
            (
                "topics",
                &["id", "name", "type", "serialization_format"][..],
            ),
            ("messages", &["topic_id", "timestamp", "data", "id"][..]),
        ] {
            let have = columns(&db, table).map_err(|e| sql(path, &last, file, e))?;
            if have.is_empty() {
                return Err(container_err(
                    path,
                    &last,
                    format!(
                        "{}no table '{table}' (a rosbag2 SQLite bag has the tables topics and \
                         messages)",
                        storage(path, file)
                    ),
                ));
            }
            let missing: Vec<&str> = cols
                .iter()
                .copied()
                .filter(|c| !have.iter().any(|h| h.eq_ignore_ascii_case(c)))
                .collect();
            if !missing.is_empty() {
                return Err(container_err(
                    path,
                    &last,
                    format!(
                        "{}the table '{table}' has no column {} (it has {}; rosbag2 writes {})",
                        storage(path, file),
                        missing
                            .iter()
                            .map(|c| format!("'{c}'"))
                            .collect::<Vec<_>>()
                            .join(", "),
                        have.join(", "),
                        cols.join(", ")
                    ),
                ));
            }
        }
        // topic id of this file -> index in `topics`
        let mut ids: HashMap<i64, usize> = HashMap::new();
        {
            let mut st = db
                .prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id")
                .map_err(|e| sql(path, &last, file, e))?;
            let mut rows = st.query([]).map_err(|e| sql(path, &last, file, e))?;
            while let Some(r) = rows.next().map_err(|e| sql(path, &last, file, e))? {
                let id: i64 = r.get(0).map_err(|e| sql(path, &last, file, e))?;
                let name: String = r.get(1).map_err(|e| sql(path, &last, file, e))?;
                let type_name: String = r.get(2).map_err(|e| sql(path, &last, file, e))?;
                let format: String = r.get(3).map_err(|e| sql(path, &last, file, e))?;
                let k = *by_name.entry(name.clone()).or_insert_with(|| {
                    topics.push(TopicDef {
                        name,
                        type_name,
                        schema_encoding: String::new(),
                        message_encoding: format,
                        count: 0,
                        first_log_ns: 0,
                        last_log_ns: 0,
                    });
                    topics.len() - 1
                });
                ids.insert(id, k);
            }
        }
        let mut st = db
            .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
            .map_err(|e| sql(path, &last, file, e))?;
        let mut rows = st.query([]).map_err(|e| sql(path, &last, file, e))?;
        while let Some(r) = rows.next().map_err(|e| sql(path, &last, file, e))? {
            let id: i64 = r.get(0).map_err(|e| sql(path, &last, file, e))?;
            let ts: i64 = r.get(1).map_err(|e| sql(path, &last, file, e))?;
            let data = r.get_ref(2).map_err(|e| sql(path, &last, file, e))?;
            let Some(&k) = ids.get(&id) else {
                return Err(container_err(
                    path,
                    &last,
                    format!(
                        "{}a message of topic id {id}, which its topics table does not define",
                        storage(path, file)
                    ),
                ));
            };
            let i = topics[k].count;
            let rusqlite::types::ValueRef::Blob(data) = data else {
                return Err(super::bag_err(
                    path,
                    format!("topic '{}', message {i}: ", topics[k].name),
                    format!(
                        "{}the data column holds {}, not the message's bytes (a BLOB)",
                        storage(path, file),
                        match data.data_type() {
                            rusqlite::types::Type::Null => "NULL",
                            rusqlite::types::Type::Integer => "an integer",
                            rusqlite::types::Type::Real => "a real number",
                            rusqlite::types::Type::Text => "text",
                            rusqlite::types::Type::Blob => "a BLOB",
                        }
                    ),
                ));
            };
            let log_ns = ts.max(0) as u64;
            let t = &mut topics[k];
            if i == 0 {
                t.first_log_ns = log_ns;
            }
            t.first_log_ns = t.first_log_ns.min(log_ns);
            t.last_log_ns = t.last_log_ns.max(log_ns);
            t.count += 1;
            f(&topics[k], i, log_ns, data)?;
            last = Some((topics[k].name.clone(), i));
        }
    }
    Ok(topics)
}

/// `SQLite: `, or `SQLite storage FILE: ` for a storage file of a bag folder (the bag
/// `path` is named first by every error).
fn storage(path: &Path, file: &Path) -> String {
    if path == file {
        "SQLite: ".to_string()
    } else {
        format!("SQLite storage {}: ", file.display())
    }
}

/// The columns of `table` (none: no such table).
fn columns(db: &rusqlite::Connection, table: &str) -> Result<Vec<String>, rusqlite::Error> {
    let mut st = db.prepare(&format!("PRAGMA table_info({table})"))?;
    let names = st.query_map([], |r| r.get::<_, String>(1))?;
    names.collect()
}

/// The error of SQLite on the storage `file` of the bag at `path`.
fn sql(path: &Path, last: &Option<(String, u64)>, file: &Path, e: rusqlite::Error) -> ReadError {
    use rusqlite::ErrorCode as C;
    let what = match e.sqlite_error_code() {
        Some(C::DatabaseCorrupt) => format!("the database is truncated or corrupt ({e})"),
        Some(C::NotADatabase) => {
            format!("not an SQLite database: its header is not SQLite's ({e})")
        }
        _ => e.to_string(),
    };
    container_err(path, last, format!("{}{what}", storage(path, file)))
}
