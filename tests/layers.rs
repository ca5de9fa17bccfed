//! The engine's modules stack in layers, each importing only those below
//! it, and nothing of the simulation names wgpu, winit or the renderer
//! (lib.rs's docs and ARCHITECTURE.md say why). This test reads
//! `engine/src`, resolves every `crate::` and `super::` path to the module
//! it names, and fails on an import that reaches up, on a loop between the
//! files of one module, and on a simulation module naming the GPU or the
//! window system.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every top-level module with its layer, from the bottom. A module may
/// import only modules of a lower layer: two modules of one layer know
/// nothing of each other.
const LAYERS: &[(&str, u32)] = &[
    ("file", 0),
    ("identity", 0),
    ("time", 0),
    ("source", 1),
    ("primitive", 1),
    ("mesh", 2),
    ("view", 3),
    ("segment", 4),
    ("raster", 4),
    ("input", 5),
    ("anim", 5),
    ("motion", 5),
    ("tiles", 5),
    ("behaviour", 7),
    ("model", 6),
    ("audio", 7),
    ("profile", 7),
    ("render", 8),
    ("editor", 9),
    ("app", 10),
    ("prelude", 11),
];

/// Modules that run without a GPU or a window: deterministic, tested
/// headless. None of them may name these crates or the renderer.
const SIMULATION: &[&str] = &[
    "file",
    "identity",
    "source",
    "time",
    "primitive",
    "mesh",
    "view",
    "segment",
    "raster",
    "anim",
    "motion",
    "tiles",
    "behaviour",
    "model",
];
const NOT_IN_SIMULATION: &[&str] = &["wgpu", "winit"];

/// One source file read as tokens, comments and literals gone.
struct Source {
    /// Its module path: `["render", "encode"]` for `render/encode.rs`.
    module: Vec<String>,
    tokens: Vec<String>,
}

fn engine_src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("engine/src")
}

fn read_sources(root: &Path) -> Vec<Source> {
    let mut out = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("engine/src is readable") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(root).unwrap().with_extension("");
                let mut module: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                if module == ["lib"] {
                    module.clear();
                }
                let text = std::fs::read_to_string(&path).expect("a source file is UTF-8");
                out.push(Source {
                    module,
                    tokens: tokens(&text),
                });
            }
        }
    }
    out.sort_by(|a, b| a.module.cmp(&b.module));
    out
}

/// Identifiers, `::` and single punctuation characters, with comments,
/// string and character literals left out (a path in a doc comment or a
/// string is not an import).
fn tokens(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == 'r' && matches!(c.get(i + 1), Some('"') | Some('#')) && raw_string(&c, i) {
            // r"..." or r#"..."#: skip to the closing quote and hashes.
            let mut j = i + 1;
            let mut hashes = 0;
            while c[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            loop {
                if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                    i = j + 1 + hashes;
                    break;
                }
                j += 1;
            }
        } else if ch == '"' {
            i += 1;
            while c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if ch == '\'' && char_literal_end(&c, i).is_some() {
            i = char_literal_end(&c, i).unwrap();
        } else if ch.is_alphanumeric() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(c[start..i].iter().collect());
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            out.push("::".into());
            i += 2;
        } else {
            if !ch.is_whitespace() {
                out.push(ch.to_string());
            }
            i += 1;
        }
    }
    out
}

fn raw_string(c: &[char], i: usize) -> bool {
    let before_ok = i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_');
    let mut j = i + 1;
    while c.get(j) == Some(&'#') {
        j += 1;
    }
    before_ok && c.get(j) == Some(&'"')
}

/// Where a character literal starting at `i` ends, if it is one (not a
/// lifetime such as `'a`).
fn char_literal_end(c: &[char], i: usize) -> Option<usize> {
    if c.get(i + 1) == Some(&'\\') {
        let mut j = i + 2;
        while j < c.len() && c[j] != '\'' {
            j += 1;
        }
        return Some(j + 1);
    }
    (c.get(i + 2) == Some(&'\'')).then_some(i + 3)
}

/// Every path a file names that starts with `crate` or `super`, resolved
/// to absolute module paths (use groups expanded, inline modules such as
/// `mod tests` taken into account for `super`).
fn crate_paths(source: &Source) -> Vec<Vec<String>> {
    let t = &source.tokens;
    let mut out = Vec::new();
    // Inline modules open at this point: (name, brace depth inside).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    while i < t.len() {
        match t[i].as_str() {
            "{" => depth += 1,
            "}" => {
                if inline.last().is_some_and(|&(_, d)| d == depth) {
                    inline.pop();
                }
                depth -= 1;
            }
            "mod" if t.get(i + 2).is_some_and(|s| s == "{") => {
                inline.push((t[i + 1].clone(), depth + 1));
            }
            "crate" | "super" if t.get(i + 1).is_some_and(|s| s == "::") => {
                // `$crate::` in a macro is the macro's crate, not a module.
                let prev = if i > 0 { t[i - 1].as_str() } else { "" };
                if prev != "$" {
                    let mut here = source.module.clone();
                    here.extend(inline.iter().map(|(n, _)| n.clone()));
                    let mut base = Vec::new();
                    let mut j = i;
                    if t[i] == "super" {
                        base = here;
                        while t.get(j) == Some(&"super".to_string())
                            && t.get(j + 1).is_some_and(|s| s == "::")
                        {
                            base.pop();
                            j += 2;
                        }
                        j -= 2;
                    }
                    let (paths, next) = path_tree(t, j + 2, base);
                    out.extend(paths);
                    i = next;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// The paths of a use tree starting at token `i` under `base`, and the
/// index after it.
fn path_tree(t: &[String], mut i: usize, base: Vec<String>) -> (Vec<Vec<String>>, usize) {
    if t.get(i).is_some_and(|s| s == "{") {
        let mut out = Vec::new();
        i += 1;
        while i < t.len() && t[i] != "}" {
            if t[i] == "," {
                i += 1;
                continue;
            }
            let (paths, next) = path_tree(t, i, base.clone());
            out.extend(paths);
            i = next;
            // `as name`, or anything else up to the next item.
            while i < t.len() && t[i] != "," && t[i] != "}" {
                i += 1;
            }
        }
        return (out, i + 1);
    }
    let mut path = base;
    while let Some(seg) = t.get(i) {
        if !(seg
            .chars()
            .next()
            .is_some_and(|c| c.is_alphanumeric() || c == '_')
            || seg == "*")
        {
            break;
        }
        if seg != "self" {
            path.push(seg.clone());
        }
        i += 1;
        if t.get(i).is_some_and(|s| s == "::") {
            i += 1;
            if t.get(i).is_some_and(|s| s == "{") {
                return path_tree(t, i, path);
            }
        } else {
            break;
        }
    }
    (vec![path], i)
}

/// The root's re-exports (`pub use primitive::{Color, ..}`): each name
/// the root gives, with the top-level module that defines it, so
/// `crate::Color` counts as an import of `primitive`.
fn root_names(sources: &[Source]) -> BTreeMap<String, String> {
    let lib = sources.iter().find(|s| s.module.is_empty()).unwrap();
    let t = &lib.tokens;
    let mut names = BTreeMap::new();
    for i in 0..t.len() {
        if t[i] == "pub" && t.get(i + 1).is_some_and(|s| s == "use") {
            let (paths, _) = path_tree(t, i + 2, Vec::new());
            for p in paths {
                if let (Some(first), Some(last)) = (p.first(), p.last()) {
                    names.insert(last.clone(), first.clone());
                }
            }
        }
    }
    names
}

/// What each file imports: (importer's module path, imported path).
fn imports(sources: &[Source]) -> Vec<(Vec<String>, Vec<String>)> {
    let roots = root_names(sources);
    let mut out = Vec::new();
    for s in sources {
        for mut p in crate_paths(s) {
            if let Some(module) = p.first().and_then(|first| roots.get(first)) {
                p.insert(0, module.clone());
            }
            out.push((s.module.clone(), p));
        }
    }
    out
}

fn layer_of(module: &str) -> Option<u32> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|&(_, l)| l)
}

/// Imports that reach a module of the same or a higher layer.
fn upward_imports(sources: &[Source]) -> Vec<String> {
    let mut bad = BTreeSet::new();
    for (from, path) in imports(sources) {
        let (Some(a), Some(b)) = (from.first(), path.first()) else {
            continue;
        };
        if a == b || a == "lib" {
            continue;
        }
        let (Some(la), Some(lb)) = (layer_of(a), layer_of(b)) else {
            continue;
        };
        if lb >= la {
            bad.insert(format!(
                "{} (layer {la}) imports {} (layer {lb})",
                from.join("/"),
                path.join("::")
            ));
        }
    }
    bad.into_iter().collect()
}

/// Loops between the files of one module (`render/encode.rs` using
/// `retain` while `retain` uses `encode`). A file's use of its own
/// ancestors or descendants is no loop: a parent module gathers its
/// children.
fn file_loops(sources: &[Source]) -> Vec<Vec<String>> {
    let files: BTreeSet<Vec<String>> = sources.iter().map(|s| s.module.clone()).collect();
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (from, path) in imports(sources) {
        // The deepest file the path lies in.
        let Some(to) = (1..=path.len())
            .rev()
            .map(|n| path[..n].to_vec())
            .find(|p| files.contains(p))
        else {
            continue;
        };
        let related = to.starts_with(&from) || from.starts_with(&to);
        if !related && !from.is_empty() {
            edges.entry(from).or_default().insert(to);
        }
    }
    // A loop is a pair of files each reachable from the other.
    let reach = |start: &Vec<String>| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![start.clone()];
        while let Some(n) = stack.pop() {
            for m in edges.get(&n).into_iter().flatten() {
                if seen.insert(m.clone()) {
                    stack.push(m.clone());
                }
            }
        }
        seen
    };
    let mut loops = BTreeSet::new();
    for f in edges.keys() {
        if reach(f).contains(f) {
            let members: Vec<String> = edges
                .keys()
                .filter(|g| reach(f).contains(*g) && reach(g).contains(f))
                .map(|g| g.join("/"))
                .collect();
            loops.insert(members);
        }
    }
    loops.into_iter().collect()
}

/// Simulation files that name wgpu, winit or the renderer.
fn simulation_naming_the_gpu(sources: &[Source]) -> Vec<String> {
    let mut bad = BTreeSet::new();
    for s in sources {
        let Some(top) = s.module.first() else {
            continue;
        };
        if !SIMULATION.contains(&top.as_str()) {
            continue;
        }
        for (i, tok) in s.tokens.iter().enumerate() {
            let is_path = s.tokens.get(i + 1).is_some_and(|n| n == "::")
                || (i > 0 && s.tokens[i - 1] == "use");
            if NOT_IN_SIMULATION.contains(&tok.as_str()) && is_path {
                bad.insert(format!("{} names {tok}", s.module.join("/")));
            }
        }
    }
    for (from, path) in imports(sources) {
        let sim = from
            .first()
            .is_some_and(|m| SIMULATION.contains(&m.as_str()));
        if sim && path.first().is_some_and(|m| m == "render") {
            bad.insert(format!("{} names {}", from.join("/"), path.join("::")));
        }
    }
    bad.into_iter().collect()
}

/// Every module under engine/src has a layer, so a new one must be placed.
#[test]
fn every_module_has_a_layer() {
    let sources = read_sources(&engine_src());
    let unplaced: BTreeSet<&str> = sources
        .iter()
        .filter_map(|s| s.module.first())
        .filter(|m| layer_of(m).is_none())
        .map(String::as_str)
        .collect();
    assert!(
        unplaced.is_empty(),
        "modules with no layer in tests/layers.rs: {unplaced:?}"
    );
}

/// No module imports one of its own layer or above.
#[test]
fn modules_import_only_layers_below() {
    let bad = upward_imports(&read_sources(&engine_src()));
    assert!(bad.is_empty(), "imports that reach up:\n{}", bad.join("\n"));
}

/// The files of a module import each other in no loop.
#[test]
fn no_loops_between_files() {
    let loops = file_loops(&read_sources(&engine_src()));
    assert!(loops.is_empty(), "import loops: {loops:?}");
}

/// The simulation names neither wgpu, winit nor `render`.
#[test]
fn the_simulation_runs_without_a_gpu() {
    let bad = simulation_naming_the_gpu(&read_sources(&engine_src()));
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The checker itself finds what it must: fed yesterday's shapes (a
/// segment taking the glTF loader's mesh store, a primitive holding its
/// light, encode and retain using each other, a camera in the renderer
/// that the animation imports), it reports each.
#[test]
fn the_checker_finds_loops_and_upward_imports() {
    let src = |module: &str, text: &str| Source {
        module: match module {
            "lib" => Vec::new(),
            _ => module.split('/').map(String::from).collect(),
        },
        tokens: tokens(text),
    };
    let sources = vec![
        src(
            "lib",
            "mod segment; pub use segment::DisplayFile; /* crate::render */",
        ),
        src(
            "segment",
            "use crate::model::MeshStore; fn f() { let s = \"crate::app\"; }",
        ),
        src("primitive", "pub enum P { Light(crate::model::Light) }"),
        src("model", "use crate::{DisplayFile, primitive::Color};"),
        src("render/encode", "use super::retain::Kept;"),
        src("render/retain", "use super::{encode::Batch, Renderer};"),
        src(
            "anim/track",
            "pub(crate) fn f(c: &crate::render::Camera2d) {}",
        ),
        src(
            "anim/timeline",
            "mod tests { use super::*; use super::super::track; }",
        ),
    ];
    assert_eq!(
        upward_imports(&sources),
        [
            "anim/track (layer 5) imports render::Camera2d (layer 8)",
            "primitive (layer 1) imports model::Light (layer 6)",
            "segment (layer 4) imports model::MeshStore (layer 6)",
        ]
    );
    assert_eq!(
        file_loops(&sources),
        [
            vec!["model", "primitive", "segment"],
            vec!["render/encode", "render/retain"],
        ]
    );
    assert_eq!(
        simulation_naming_the_gpu(&sources),
        vec!["anim/track names render::Camera2d".to_string()]
    );
}
