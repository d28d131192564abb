//! A scene's background alone: each lab's scaffold leaves its object out while
//! [`background_only`] runs, so that the test of the skeletons' pictures can
//! tell where the solution's object is and whether the skeleton shows one there.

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
