//! The structure a newcomer draws from the imports has no cycle (ARCHITECTURE.md, "Where the
//! code lives"): read every source file of the crate, collect the `crate::…` paths its
//! non-test code names, and check that neither the files nor the folders they sit in depend on
//! each other in a circle, and that the leaves stay leaves.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path (`spill::free_fall`, `simulation`) → the modules its code names.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    let mut dirs = vec![root.clone()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    let mut modules = BTreeMap::new();
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy();
        if name == "mod.rs" || name == "lib.rs" {
            continue; // declarations only
        }
        let rel = f.strip_prefix(&root).unwrap().with_extension("");
        let module = rel.to_string_lossy().replace('/', "::");
        let text = std::fs::read_to_string(f).unwrap();
        // The unit tests may reach anything; the structure is that of the code they test.
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap();
        let mut deps = BTreeSet::new();
        for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
            for (k, _) in line.match_indices("crate::") {
                let path: String = line[k + 7..]
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase() || *c == '_' || *c == ':')
                    .collect();
                let parts: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
                if let Some(first) = parts.first() {
                    deps.insert(match parts.get(1) {
                        Some(second) => format!("{first}::{second}"),
                        None => first.to_string(),
                    });
                }
            }
        }
        modules.insert(module, deps);
    }
    // Keep only edges to modules that exist (a two-part path may name an item of a file).
    let names: BTreeSet<String> = modules.keys().cloned().collect();
    for deps in modules.values_mut() {
        *deps = deps
            .iter()
            .map(|d| {
                if names.contains(d) {
                    d.clone()
                } else {
                    d.split("::").next().unwrap().to_string()
                }
            })
            .filter(|d| names.contains(d))
            .collect();
    }
    for (m, deps) in modules.iter_mut() {
        deps.remove(m);
    }
    modules
}

/// A cycle in `graph`, if there is one, as the list of its nodes.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        u: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(u.to_string(), 1);
        stack.push(u.to_string());
        for v in graph.get(u).into_iter().flatten() {
            match state.get(v.as_str()) {
                Some(1) => {
                    let at = stack.iter().position(|s| s == v).unwrap();
                    let mut c = stack[at..].to_vec();
                    c.push(v.clone());
                    return Some(c);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(v, graph, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(u.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for u in graph.keys() {
        if !state.contains_key(u.as_str()) {
            if let Some(c) = visit(u, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn folder(module: &str) -> String {
    module.split("::").next().unwrap().to_string()
}

#[test]
fn no_module_of_the_crate_imports_itself_through_a_cycle() {
    let files = imports();
    assert!(files.len() >= 25, "read the crate's files: {}", files.len());
    assert!(
        files["simulation"].contains("slide::sliding"),
        "the reader sees imports"
    );
    assert_eq!(find_cycle(&files), None);
}

#[test]
fn the_folders_form_a_pipeline_without_cycles_and_base_is_a_leaf() {
    let mut folders: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, deps) in imports() {
        let f = folder(&m);
        let entry = folders.entry(f.clone()).or_default();
        entry.extend(deps.iter().map(|d| folder(d)).filter(|d| *d != f));
    }
    assert_eq!(find_cycle(&folders), None);
    for leaf in ["base", "heightfield"] {
        assert_eq!(
            folders[leaf],
            BTreeSet::new(),
            "{leaf} must use no other part of the model"
        );
    }
    // Only the adapters above the simulation may use it.
    for (f, deps) in &folders {
        if deps.contains("simulation") {
            assert_eq!(f, "io", "{f} uses the simulation");
        }
    }
}

/// The detector itself finds a cycle where there is one.
#[test]
fn a_cycle_is_found_where_there_is_one() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.insert("a".into(), ["b".to_string()].into());
    g.insert("b".into(), ["c".to_string()].into());
    g.insert("c".into(), ["a".to_string()].into());
    assert_eq!(
        find_cycle(&g),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    g.insert("c".into(), BTreeSet::new());
    assert_eq!(find_cycle(&g), None);
}
