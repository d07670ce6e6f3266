//! The phrases the headers of `population` and `headless` share: the development limits,
//! and the controller and task a lineage runs (each left out where it is the default).

use crate::model::{Controller, DevParams, Encoding, Task};

/// "20 steps, 10 stem cells", or for direct genomes "direct genomes, at most 20 modules".
pub fn limits(params: &DevParams, encoding: Encoding) -> String {
    match encoding {
        Encoding::Grn => format!("{} steps, {} stem cells", params.max_steps, params.max_stem_cells),
        Encoding::Direct => format!("direct genomes, at most {} modules", params.max_modules),
    }
}

/// ", controller grn" for a lineage not run by the paper's oscillator.
pub fn controller_note(controller: Controller) -> String {
    match controller {
        Controller::Oscillator => String::new(),
        c => format!(", controller {c}"),
    }
}

/// ", task steps" for a lineage not on flat ground.
pub fn task_note(task: Task) -> String {
    match task {
        Task::Flat => String::new(),
        t => format!(", task {t}"),
    }
}
