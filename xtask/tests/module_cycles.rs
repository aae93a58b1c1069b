//! No import cycle among the modules of any library crate of the workspace.
//!
//! Every `src/**/*.rs` of a crate with a `src/lib.rs` is read (the library only: `main.rs`
//! and `src/bin/` are other crates), comments and literals are skipped, and every path
//! that starts with `crate::`, `super::` or `self::` (in `use` trees, grouped or not, and
//! in expressions and types) is resolved to the module it names: the longest prefix of the
//! path that is a module file, or, for an item the crate root re-exports (`crate::Sph` for
//! `pub use fluid::Sph`), the module it comes from.
//!
//! The rule is per level of the module tree: the modules declared by one parent (the
//! crate's top-level modules, or the submodules of one module) must form a graph without a
//! cycle, where a reference from anywhere inside one of them (its file or its submodules)
//! to anywhere inside a sibling is an edge between the two. A module and its own
//! submodules are one unit, so a submodule using its parent's helpers (`use super::...`)
//! while the parent calls into it is not a cycle; the crate root, which declares and
//! re-exports every module, is not a node. Unit-test modules (`#[cfg(test)] mod name {`)
//! are left out: like the dev-dependencies of `layers.rs`, a test may use any module.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module's path below the crate root (`["load", "sph"]` for `src/load/sph.rs`).
type ModPath = Vec<String>;

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    PathSep,
    Open,
    Close,
    Comma,
    Star,
    Dollar,
    Other,
}

/// The tokens of Rust source that matter for paths; comments, strings, chars and numbers
/// are dropped (a number or literal becomes [`Token::Other`]).
fn tokens(src: &str) -> Vec<Token> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let ident_char = |ch: char| ch.is_alphanumeric() || ch == '_';
    // A (raw or byte) string literal starting at `i`, returning the index after it.
    let string_end = |mut i: usize| -> Option<usize> {
        if c[i] == 'b' {
            i += 1;
        }
        if c.get(i) == Some(&'r') {
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                return None;
            }
            j += 1;
            loop {
                if j >= c.len() {
                    return Some(j);
                }
                if c[j] == '"' && (1..=hashes).all(|h| c.get(j + h) == Some(&'#')) {
                    return Some(j + 1 + hashes);
                }
                j += 1;
            }
        }
        if c.get(i) != Some(&'"') {
            return None;
        }
        let mut j = i + 1;
        while j < c.len() && c[j] != '"' {
            j += if c[j] == '\\' { 2 } else { 1 };
        }
        Some(j + 1)
    };
    while i < c.len() {
        let ch = c[i];
        let next = c.get(i + 1).copied();
        if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && next == Some('*') {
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
        } else if let Some(end) = (ch == '"' || ch == 'r' || ch == 'b')
            .then(|| string_end(i))
            .flatten()
        {
            out.push(Token::Other);
            i = end;
        } else if ch == '\'' {
            // A char literal ('x', '\n', '\u{..}'), else a lifetime or label.
            if next == Some('\\') {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push(Token::Other);
            } else if c.get(i + 2) == Some(&'\'') {
                i += 3;
                out.push(Token::Other);
            } else {
                i += 1;
            }
        } else if ch.is_ascii_digit() {
            while i < c.len()
                && (ident_char(c[i])
                    || (c[i] == '.' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit())))
            {
                i += 1;
            }
            out.push(Token::Other);
        } else if ident_char(ch) {
            let start = i;
            while i < c.len() && ident_char(c[i]) {
                i += 1;
            }
            out.push(Token::Ident(c[start..i].iter().collect()));
        } else {
            i += 1;
            out.push(match ch {
                ':' if next == Some(':') => {
                    i += 1;
                    Token::PathSep
                }
                '{' => Token::Open,
                '}' => Token::Close,
                ',' => Token::Comma,
                '*' => Token::Star,
                '$' => Token::Dollar,
                _ => Token::Other,
            });
        }
    }
    out
}

/// The paths of the use tree or path starting at `t[i]` (after a `::`), each with the name
/// it is bound to (`as` alias or last segment), prefixed by `prefix`.
fn use_tree(t: &[Token], mut i: usize, mut prefix: Vec<String>) -> Vec<(Vec<String>, String)> {
    loop {
        match t.get(i) {
            Some(Token::Open) => {
                let mut out = Vec::new();
                let mut depth = 0;
                let mut start = i + 1;
                // Each element of the group is a tree of its own.
                for (j, tok) in t.iter().enumerate().skip(i) {
                    match tok {
                        Token::Open => depth += 1,
                        Token::Close | Token::Comma if depth == 1 => {
                            if j > start {
                                out.extend(use_tree(t, start, prefix.clone()));
                            }
                            start = j + 1;
                            if *tok == Token::Close {
                                break;
                            }
                        }
                        Token::Close => depth -= 1,
                        _ => {}
                    }
                }
                return out;
            }
            Some(Token::Ident(s)) => {
                if s != "self" {
                    prefix.push(s.clone());
                }
                if t.get(i + 1) == Some(&Token::PathSep) {
                    i += 2;
                    continue;
                }
                let name = match (t.get(i + 1), t.get(i + 2)) {
                    (Some(Token::Ident(a)), Some(Token::Ident(alias))) if a == "as" => {
                        alias.clone()
                    }
                    _ => prefix.last().cloned().unwrap_or_default(),
                };
                return vec![(prefix, name)];
            }
            _ => {
                let name = prefix.last().cloned().unwrap_or_default();
                return vec![(prefix, name)];
            }
        }
    }
}

/// One library crate: its modules and the source of each.
struct Crate {
    name: String,
    /// Module path to (file relative to the crate, source).
    modules: BTreeMap<ModPath, (String, String)>,
}

impl Crate {
    fn read(name: &str, dir: &Path) -> Self {
        let src = dir.join("src");
        let mut files = Vec::new();
        collect_rs(&src, &mut files);
        let mut modules = BTreeMap::new();
        for f in files {
            let rel = f.strip_prefix(&src).unwrap();
            let mut segs: ModPath = rel
                .with_extension("")
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if segs[0] == "main" || segs[0] == "bin" {
                continue;
            }
            if segs.last().is_some_and(|s| s == "mod" || s == "lib") {
                segs.pop();
            }
            let text = std::fs::read_to_string(&f).unwrap();
            let shown = format!("{}", Path::new("src").join(rel).display());
            modules.insert(segs, (shown, text));
        }
        Self {
            name: name.to_owned(),
            modules,
        }
    }

    /// The edges of the sibling graphs: (parent, from child, to child) -> the evidence,
    /// `file uses path`.
    fn edges(&self) -> BTreeMap<(ModPath, String, String), BTreeSet<String>> {
        let reexports = self.root_reexports();
        let mut edges: BTreeMap<_, BTreeSet<String>> = BTreeMap::new();
        for (module, (file, text)) in &self.modules {
            if module.is_empty() {
                continue;
            }
            for (target, written) in self.references(module, text, &reexports) {
                let common = module
                    .iter()
                    .zip(&target)
                    .take_while(|(a, b)| a == b)
                    .count();
                if common == module.len() || common == target.len() {
                    // The same unit: a module and its ancestor or descendant.
                    continue;
                }
                edges
                    .entry((
                        module[..common].to_vec(),
                        module[common].clone(),
                        target[common].clone(),
                    ))
                    .or_default()
                    .insert(format!("{file} uses {written}"));
            }
        }
        edges
    }

    /// The items `lib.rs` re-exports (`pub use fluid::{Sph, SphSpecies}`): name to path.
    fn root_reexports(&self) -> BTreeMap<String, Vec<String>> {
        let Some((_, root)) = self.modules.get(&Vec::new()) else {
            return BTreeMap::new();
        };
        let t = tokens(root);
        let mut out = BTreeMap::new();
        for i in 0..t.len() {
            if t[i] == Token::Ident("use".into()) {
                for (mut path, name) in use_tree(&t, i + 1, Vec::new()) {
                    if path.first().is_some_and(|s| s == "crate") {
                        path.remove(0);
                    }
                    if path
                        .first()
                        .is_some_and(|s| self.modules.contains_key(&vec![s.clone()]))
                    {
                        out.insert(name, path);
                    }
                }
            }
        }
        out
    }

    /// The module a path names from `base`: its longest prefix that is a module.
    fn resolve(
        &self,
        mut base: ModPath,
        path: &[String],
        reexports: &BTreeMap<String, Vec<String>>,
    ) -> ModPath {
        let mut rest = path;
        while rest.first().is_some_and(|s| s == "super") {
            base.pop();
            rest = &rest[1..];
        }
        if base.is_empty()
            && let Some(first) = rest.first()
            && !self.modules.contains_key(&vec![first.clone()])
            && let Some(full) = reexports.get(first)
        {
            return self.resolve(Vec::new(), full, &BTreeMap::new());
        }
        for s in rest {
            let mut next = base.clone();
            next.push(s.clone());
            if !self.modules.contains_key(&next) {
                break;
            }
            base = next;
        }
        base
    }

    /// Every `crate::`, `super::` and `self::` path of `module`'s source, resolved, with
    /// the path as written.
    fn references(
        &self,
        module: &ModPath,
        text: &str,
        reexports: &BTreeMap<String, Vec<String>>,
    ) -> Vec<(ModPath, String)> {
        let t = tokens(text);
        let mut out = Vec::new();
        // The open braces: whether each opened an inline `mod name {`, and a unit-test one
        // (`#[cfg(test)] mod name {`).
        let mut braces: Vec<(bool, bool)> = Vec::new();
        let ident = |k: usize, s: &str| t.get(k) == Some(&Token::Ident(s.into()));
        for i in 0..t.len() {
            if braces.iter().any(|&(_, test)| test) && t[i] != Token::Open && t[i] != Token::Close {
                continue;
            }
            match &t[i] {
                Token::Open => {
                    let inline_mod =
                        i >= 2 && ident(i - 2, "mod") && matches!(t[i - 1], Token::Ident(_));
                    let test = inline_mod && i >= 7 && ident(i - 7, "cfg") && ident(i - 5, "test");
                    braces.push((inline_mod, test));
                }
                Token::Close => {
                    braces.pop();
                }
                Token::Ident(kw)
                    if (kw == "crate" || kw == "super" || kw == "self")
                        && t.get(i + 1) == Some(&Token::PathSep)
                        && (i == 0 || !matches!(t[i - 1], Token::PathSep | Token::Dollar)) =>
                {
                    let inline = braces.iter().filter(|&&(m, _)| m).count();
                    for (path, _) in use_tree(&t, i + 2, Vec::new()) {
                        let written = format!("{kw}::{}", path.join("::"));
                        let (base, path) = match kw.as_str() {
                            "crate" => (Vec::new(), path),
                            _ => {
                                // `self` and each `super` first leave the inline modules.
                                let mut hops = path.iter().take_while(|s| *s == "super").count()
                                    + usize::from(kw == "super");
                                if hops <= inline && kw == "super" || kw == "self" && inline > 0 {
                                    continue;
                                }
                                hops -= inline.min(hops);
                                let mut base = module.clone();
                                base.truncate(module.len().saturating_sub(hops));
                                let rest = path.into_iter().skip_while(|s| s == "super");
                                (base, rest.collect())
                            }
                        };
                        out.push((self.resolve(base, &path, reexports), written));
                    }
                }
                _ => {}
            }
        }
        out
    }

    /// One cycle per strongly connected component of each sibling graph, as
    /// `parent: a -> b -> a` with the evidence of each edge.
    fn cycles(&self) -> Vec<String> {
        let edges = self.edges();
        let mut graphs: BTreeMap<&ModPath, BTreeMap<&str, BTreeSet<&str>>> = BTreeMap::new();
        for (parent, from, to) in edges.keys() {
            graphs
                .entry(parent)
                .or_default()
                .entry(from)
                .or_default()
                .insert(to);
        }
        let mut out = Vec::new();
        for (parent, graph) in graphs {
            let mut seen = BTreeSet::new();
            for &start in graph.keys() {
                if seen.contains(start) {
                    continue;
                }
                let Some(cycle) = cycle_through(graph.clone(), start) else {
                    continue;
                };
                seen.extend(cycle.iter().copied());
                let level = if parent.is_empty() {
                    "the crate's top-level modules".to_owned()
                } else {
                    format!("the submodules of {}", parent.join("::"))
                };
                let mut msg = format!("{}, {level}: {}", self.name, cycle.join(" -> "));
                for w in cycle.windows(2) {
                    let evidence = &edges[&(parent.clone(), w[0].to_owned(), w[1].to_owned())];
                    msg += &format!(
                        "\n    {} -> {}: {}",
                        w[0],
                        w[1],
                        evidence.iter().cloned().collect::<Vec<_>>().join("; ")
                    );
                }
                out.push(msg);
            }
        }
        out
    }
}

/// The shortest cycle through `start`, as `start, ..., start`, if any (breadth first).
fn cycle_through<'a>(
    graph: BTreeMap<&'a str, BTreeSet<&'a str>>,
    start: &'a str,
) -> Option<Vec<&'a str>> {
    let mut previous: BTreeMap<&str, &str> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(n) = queue.pop_front() {
        for &m in graph.get(n).into_iter().flatten() {
            if m == start {
                let mut cycle = vec![n];
                let mut k = n;
                while k != start {
                    k = previous[k];
                    cycle.push(k);
                }
                cycle.reverse();
                cycle.push(start);
                return Some(cycle);
            }
            if !previous.contains_key(m) {
                previous.insert(m, n);
                queue.push_back(m);
            }
        }
    }
    None
}

fn collect_rs(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            collect_rs(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every library crate of the workspace: `crates/*` and `xtask` with a `src/lib.rs`.
fn library_crates() -> Vec<Crate> {
    let root = xtask::workspace_root();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.push(root.join("xtask"));
    dirs.sort();
    dirs.iter()
        .filter(|d| d.join("src/lib.rs").is_file())
        .map(|d| Crate::read(&d.file_name().unwrap().to_string_lossy(), d))
        .collect()
}

#[test]
fn no_crate_has_an_import_cycle_among_its_modules() {
    let crates = library_crates();
    let names: BTreeSet<&str> = crates.iter().map(|c| c.name.as_str()).collect();
    for c in [
        "pmcore", "pm-md", "pm-dpd", "pm-sph", "pm-walls", "pm-io", "pm-cli", "xtask",
    ] {
        assert!(names.contains(c), "library crate {c} not found: {names:?}");
    }
    let cycles: Vec<String> = crates.iter().flat_map(Crate::cycles).collect();
    assert!(
        cycles.is_empty(),
        "import cycles among modules:\n{}",
        cycles.join("\n")
    );
}

/// A crate from `(file under src, source)` pairs.
fn synthetic(files: &[(&str, &str)]) -> Crate {
    let mut modules = BTreeMap::new();
    for (file, text) in files {
        let mut segs: ModPath = file
            .trim_end_matches(".rs")
            .split('/')
            .map(String::from)
            .collect();
        if segs == ["lib"] {
            segs.clear();
        }
        modules.insert(segs, (format!("src/{file}"), text.to_string()));
    }
    Crate {
        name: "synthetic".into(),
        modules,
    }
}

#[test]
fn the_detector_finds_cycles_through_groups_reexports_and_submodules() {
    let lib = "mod a; mod b; mod c; pub use c::Thing;";
    // a -> b by a grouped use, b -> c by an item the root re-exports, used in an
    // expression, c -> a from c's submodule: one cycle of three. The comment and the
    // string in b.rs would close a -> b -> a if they were read.
    let found = synthetic(&[
        ("lib.rs", lib),
        ("a.rs", "use crate::{x::y, b::{self, f}};"),
        (
            "b.rs",
            "fn g() -> &'static str { crate::Thing::new(); \"crate::a::h\" } // crate::a::f",
        ),
        ("c.rs", "mod inner; pub struct Thing;"),
        ("c/inner.rs", "use super::super::a::Z; /* crate::b::f */"),
    ])
    .cycles();
    assert_eq!(
        found.len(),
        1,
        "one cycle expected, found {}: {found:?}",
        found.len()
    );
    assert!(
        found[0].starts_with("synthetic, the crate's top-level modules: a -> b -> c -> a\n"),
        "{}",
        found[0]
    );
    assert!(
        found[0].contains("c -> a: src/c/inner.rs uses super::super::a::Z"),
        "{}",
        found[0]
    );
    // A submodule using its parent while the parent uses it is one unit, a `super::` in
    // an inline module stays in its file, a unit-test module's `crate::a` (which would
    // close a -> b -> c -> a) is left out, and siblings one way only are no cycle.
    let clean = synthetic(&[
        ("lib.rs", lib),
        ("a.rs", "use crate::b::f; mod tests { use super::*; }"),
        (
            "b.rs",
            "mod inner; use inner::q; pub fn helper() { crate::c::h(); }",
        ),
        (
            "b/inner.rs",
            "use super::helper; mod tests { use super::super::helper; }",
        ),
        ("b/other.rs", "use super::inner::q;"),
        (
            "c.rs",
            "fn t() {} mod inline { use super::t; } #[cfg(test)] mod tests { use crate::a::f; }",
        ),
    ])
    .cycles();
    assert!(clean.is_empty(), "{clean:?}");
    // The submodules of one module are a graph of their own.
    let nested = synthetic(&[
        ("lib.rs", lib),
        ("b.rs", "mod inner; mod other;"),
        ("b/inner.rs", "use super::other::x;"),
        ("b/other.rs", "use crate::b::inner::y;"),
    ])
    .cycles();
    assert_eq!(nested.len(), 1, "{nested:?}");
    assert!(
        nested[0].starts_with("synthetic, the submodules of b: inner -> other -> inner\n"),
        "{}",
        nested[0]
    );
}
