//! The session's tree of generations as rows of text: each root, then depth first, a
//! generation's first child on its line and each later one an indented branch. The history
//! window lists them; `watchmaker session` prints them.

use super::{Origin, Session};

/// One line of the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Row {
    pub node: usize,
    /// How many branches deep it is.
    pub depth: usize,
}

/// The session's nodes in the order the window lists them: each root, then depth first,
/// the first child on its parent's line and later ones a level deeper.
pub fn rows(session: &Session) -> Vec<Row> {
    let mut rows = Vec::with_capacity(session.nodes.len());
    let roots = (0..session.nodes.len()).filter(|&n| session.nodes[n].parent().is_none());
    let mut stack: Vec<Row> = roots.map(|node| Row { node, depth: 0 }).collect();
    stack.reverse();
    while let Some(row) = stack.pop() {
        rows.push(row);
        let children: Vec<usize> = session.children(row.node).collect();
        for (k, &node) in children.iter().enumerate().rev() {
            let depth = row.depth + usize::from(k > 0);
            stack.push(Row { node, depth });
        }
    }
    rows
}

/// "gen 3 · robot 5 of gen 2 · picked 4 (31 blocks)".
pub fn row_text(session: &Session, node: usize) -> String {
    let n = &session.nodes[node];
    let origin = match &n.origin {
        Origin::Random => format!("random, seed {}", n.settings.seed),
        Origin::Bred { from, robot } => {
            format!("robot {} of gen {}", robot + 1, session.nodes[*from].generation)
        }
        Origin::Loaded { genomes, .. } => match genomes.as_slice() {
            [one] => format!("loaded {}", one.source),
            [first, rest @ ..] => format!("loaded {} and {} more", first.source, rest.len()),
            [] => "loaded nothing".into(),
        },
        Origin::Searched { from, robot, run } => match robot {
            Some(r) => format!(
                "automated from robot {} of gen {} ({})",
                r + 1,
                session.nodes[*from].generation,
                run.summary()
            ),
            None => format!("automated run ({})", run.summary()),
        },
        Origin::Learned {
            from,
            robot,
            learning,
        } => format!(
            "gait learned for robot {} of gen {} ({})",
            robot + 1,
            session.nodes[*from].generation,
            learning.summary()
        ),
    };
    let picked = match n.picked {
        Some(k) => format!(
            " · picked {} ({} blocks)",
            k + 1,
            n.sizes.get(k).copied().unwrap_or(0)
        ),
        None => String::new(),
    };
    let branches = session.children(node).count();
    let fork = if branches > 1 {
        format!(" · {branches} branches")
    } else {
        String::new()
    };
    let task = match n.settings.task {
        crate::model::Task::Flat => String::new(),
        task => format!(" · {task}"),
    };
    format!("gen {}{task} · {origin}{picked}{fork}", n.generation)
}
