//! A scene's background alone: each lab's scaffold leaves its object out while
//! [`background_only`] runs, so that the test of the skeletons' pictures can
//! tell where the solution's object is and whether the skeleton shows one there;
//! and the placeholder a skeleton draws its object as, where a task still
//! marked would leave only that background to see ([`placeholder_note`]).

thread_local! {
    static BACKGROUND_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `draw` with the labs' objects left out on this thread: the environment
/// labs' objects, the meshes of the normal-mapping labs and of relief_mapping,
/// and planar_mirror's mirror (its scene drawn as if the mirror were wall).
pub fn background_only<T>(draw: impl FnOnce() -> T) -> T {
    struct Reset;
    impl Drop for Reset {
        fn drop(&mut self) {
            BACKGROUND_ONLY.set(false);
        }
    }
    let _reset = Reset;
    BACKGROUND_ONLY.set(true);
    draw()
}

/// Whether this thread draws within [`background_only`].
pub fn hides_objects() -> bool {
    BACKGROUND_ONLY.get()
}

/// Where one of the `todos` of `lab` that `hides(task)` picks is left marked, the
/// scaffold draws the object as its placeholder (`shaders/common/placeholder.glsl`,
/// the `PLACEHOLDER` define): the note that says so, naming each such task by
/// its handout's number. `None` where none is: the object is drawn as coded.
pub fn placeholder_note(
    lab: &str,
    todos: &[crate::core::preprocess::Todo],
    hides: impl Fn(&str) -> bool,
) -> Option<String> {
    let mut named: Vec<String> = vec![];
    for t in todos.iter().filter(|t| hides(&t.task)) {
        let n = super::handout::number(lab, &t.task).map_or(String::new(), |n| format!("{n} "));
        let name = format!("{n}(`{}`)", t.task);
        if !named.contains(&name) {
            named.push(name);
        }
    }
    let (tasks, are) = match named.len() {
        0 => return None,
        1 => ("task", "is"),
        _ => ("tasks", "are"),
    };
    Some(format!(
        "the object is drawn grey and striped until {tasks} {} {are} done",
        named.join(" and ")
    ))
}
