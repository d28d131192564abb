//! Partial credit: a probe runs the running side's code for its own tasks only,
//! and the solution's for every other task it calls, so that a task's points
//! depend on that task's code alone. [`Mixed`] does it for a lab's Rust trait
//! (declared with [`crate::tasks!`], which writes the forwarding once);
//! [`super::splice`] does it for its GLSL.

/// A lab's trait implemented by two sides: each task by `side` where `own`
/// names it, by `solution` otherwise. A given method (a trait default) that
/// `own` does not name runs its default body on the mixture itself, so the
/// tasks it calls are mixed too.
pub struct Mixed<'a, T: ?Sized> {
    pub side: &'a T,
    pub solution: &'a T,
    pub own: &'a [&'a str],
}

impl<T: ?Sized> Mixed<'_, T> {
    pub fn owns(&self, task: &str) -> bool {
        self.own.contains(&task)
    }
}

/// Each task by name with its arguments: name, and the type's name where an
/// argument mutant can change it (values, not references).
#[doc(hidden)]
pub type Arguments = Vec<(&'static str, Vec<(&'static str, Option<&'static str>)>)>;

/// What an argument mutant changes in one task's arguments (from 0).
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Change {
    /// The argument replaced by [`FixedArgument::fixed`]'s value.
    Fix(usize),
    /// Two arguments of one type exchanged.
    Swap(usize, usize),
}

/// A lab's trait implemented by `side` with `change` made to the arguments of
/// task `task`: the tests' argument mutants. A task whose tests all still pass
/// when it ignores an argument, or takes two for each other, is graded more
/// loosely than it is specified.
#[doc(hidden)]
pub struct Fixed<'a, T: ?Sized> {
    pub side: &'a T,
    pub task: &'a str,
    pub change: Change,
}

impl<T: ?Sized> Fixed<'_, T> {
    /// `value`, argument `k` of `task`, as the change makes it; `given` holds
    /// every argument of the call as it came ([`FixedArgument::boxed`]).
    pub fn argument<A: FixedArgument>(
        &self,
        task: &str,
        k: usize,
        value: A,
        given: &[Option<Box<dyn std::any::Any>>],
    ) -> A {
        let changed = match self.change {
            _ if self.task != task => None,
            Change::Fix(i) if i == k => A::fixed(),
            Change::Swap(i, j) if k == i || k == j => {
                let other = given.get(if k == i { j } else { i });
                other.and_then(Option::as_deref).and_then(A::from_any)
            }
            _ => None,
        };
        changed.unwrap_or(value)
    }
}

/// The value an argument mutant gives in place of a task's argument: one no
/// case is built around (the identity where a matrix is ignored, as a student
/// who forgot it would have it). References have none: what they lend (a GL
/// context, a mesh, a callback) cannot be made up, nor exchanged.
#[doc(hidden)]
pub trait FixedArgument: Sized {
    /// By default (a reference), none.
    fn fixed() -> Option<Self> {
        None
    }

    /// A copy of this argument, for a swap.
    fn boxed(&self) -> Option<Box<dyn std::any::Any>> {
        None
    }

    /// The argument of this type that `other` holds, for a swap.
    fn from_any(_other: &dyn std::any::Any) -> Option<Self> {
        None
    }

    /// The type's name: a swap exchanges two arguments of one type.
    fn kind() -> &'static str {
        std::any::type_name::<Self>()
    }
}

impl<T: ?Sized> FixedArgument for &T {}

impl<T: ?Sized> FixedArgument for &mut T {}

/// `FixedArgument` for each type, its value an expression.
#[doc(hidden)]
#[macro_export]
macro_rules! fixed_arguments {
    ($($t:ty => $v:expr),* $(,)?) => {
        $(impl $crate::lab::mixed::FixedArgument for $t {
            fn fixed() -> Option<Self> {
                Some($v)
            }
            fn boxed(&self) -> Option<Box<dyn std::any::Any>> {
                Some(Box::new(self.clone()))
            }
            fn from_any(other: &dyn std::any::Any) -> Option<Self> {
                other.downcast_ref::<Self>().cloned()
            }
        })*
    };
}

fixed_arguments! {
    f32 => 0.37,
    u32 => 5,
    i32 => 3,
    bool => true,
    i64 => 2,
    usize => 3,
    glam::Vec2 => glam::Vec2::new(0.25, 0.75),
    glam::Vec3 => glam::Vec3::Z,
    glam::Vec4 => glam::Vec4::new(0.0, 0.0, 1.0, 1.0),
    glam::Mat4 => glam::Mat4::IDENTITY,
    [glam::Vec2; 3] => [glam::Vec2::ZERO, glam::Vec2::X, glam::Vec2::Y],
    [glam::Vec3; 3] => [glam::Vec3::ZERO, glam::Vec3::X, glam::Vec3::Y],
    [bool; 6] => [true; 6],
    [i32; 4] => [0, 0, 64, 64],
    std::ops::Range<usize> => 0..1,
}

/// Declares a lab's student trait, `pub trait Tasks: Sync { … }`, and implements
/// it for [`Mixed`]. Each method is a task, except those written
/// `fn name(&self, …) -> R = path;`: given, with `path(self, …)` as their
/// default body (a student may override them). Also declares
/// `pub const RUST_TASKS: &[(&str, bool)]`, every method by name with whether
/// it is given; [`names`] lists the tasks.
#[macro_export]
macro_rules! tasks {
    (
        $(#[$trait_meta:meta])*
        pub trait $name:ident: Sync {
            $(
                $(#[$meta:meta])*
                fn $f:ident(&self $(, $a:ident: $t:ty)* $(,)?) $(-> $r:ty)? $(= $given:path)?;
            )*
        }
    ) => {
        $(#[$trait_meta])*
        pub trait $name: Sync {
            $(
                $crate::__task_decl! { $(#[$meta])* $f ($($a: $t),*) ($($r)?) ($($given)?) }
            )*
        }

        impl $name for $crate::lab::Mixed<'_, dyn $name + '_> {
            $(
                fn $f(&self $(, $a: $t)*) $(-> $r)? {
                    if self.owns(stringify!($f)) {
                        self.side.$f($($a),*)
                    } else {
                        $crate::__task_else!(self, $f, ($($a),*) $(, $given)?)
                    }
                }
            )*
        }

        impl $name for $crate::lab::mixed::Fixed<'_, dyn $name + '_> {
            $(
                #[allow(unused_assignments, unused_mut, unused_variables)]
                fn $f(&self $(, $a: $t)*) $(-> $r)? {
                    let given: &[Option<Box<dyn std::any::Any>>] =
                        &[$($crate::lab::mixed::FixedArgument::boxed(&$a)),*];
                    let mut k = 0;
                    $(
                        let $a = self.argument(stringify!($f), k, $a, given);
                        k += 1;
                    )*
                    self.side.$f($($a),*)
                }
            )*
        }

        /// The trait's methods by name, in declaration order, and whether each is
        /// given (not a task).
        pub const RUST_TASKS: &[(&str, bool)] = &[$($crate::__task_name!($f $(, $given)?)),*];

        /// Each method's arguments by name, with their types' names where an
        /// argument mutant can change them ([`crate::lab::mixed::Fixed`]).
        #[doc(hidden)]
        pub fn rust_arguments() -> $crate::lab::mixed::Arguments {
            vec![$(
                (stringify!($f), vec![$(
                    (stringify!($a), <$t as $crate::lab::mixed::FixedArgument>::fixed()
                        .map(|_| <$t as $crate::lab::mixed::FixedArgument>::kind()))
                ),*])
            ),*]
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __task_decl {
    ($(#[$meta:meta])* $f:ident ($($a:ident: $t:ty),*) ($($r:ty)?) ()) => {
        $(#[$meta])* fn $f(&self $(, $a: $t)*) $(-> $r)?;
    };
    ($(#[$meta:meta])* $f:ident ($($a:ident: $t:ty),*) ($($r:ty)?) ($given:path)) => {
        $(#[$meta])* fn $f(&self $(, $a: $t)*) $(-> $r)? { $given(self $(, $a)*) }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __task_else {
    ($s:ident, $f:ident, ($($a:ident),*)) => {
        $s.solution.$f($($a),*)
    };
    ($s:ident, $f:ident, ($($a:ident),*), $given:path) => {
        $given($s $(, $a)*)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __task_name {
    ($f:ident) => {
        (stringify!($f), false)
    };
    ($f:ident, $given:path) => {
        (stringify!($f), true)
    };
}

/// A lab: its type, its `INFO`, and its `impl Lab`, from the declaration.
///
/// ```text
/// crate::lab! {
///     pub struct Refraction { environment: em::Tasks }
///     info: "refraction", "Refraction …", "Réfraction …", render::SCENES;
///     probes: probes::all;        // fn(&Refraction) -> Vec<Probe>
///     bench: bench::run;          // Lab::bench's arguments after &self
///     scenes: |lab: &Self| app::Window(lab.environment), render::scene, "sphere_two";
/// }
/// ```
///
/// The `info:` line is the `INFO` constant (name, title, slides, scenes, and
/// after `truth: [...]` the scenes only the trusted side draws, where a lab
/// has any).
/// Each hook line names the function that provides that method of
/// [`Lab`](crate::lab::Lab), called with the lab and the method's arguments; a
/// hook left out keeps the trait's default, written there. A lab whose content
/// is scenes drawn by a [`SceneWindow`](crate::envmap::window::SceneWindow)
/// names it instead of `render:` and `window:` (`scenes:` the window made from
/// the lab, the named scenes, the window's first): both are then written from it. What follows from
/// the declaration alone is its [`Declared`](crate::lab::Declared) half: `info`,
/// `rust_tasks` (the `RUST_TASKS` of [`crate::tasks!`]) and `mixing` (the lab on
/// a [`Mixed`](crate::lab::Mixed) exercise side).
///
/// `pub struct Lab { field: other::Tasks }` declares
/// `Lab<'a> { tasks: Sides<'a, dyn Tasks>, field: &'a dyn other::Tasks }`, whose
/// fields are other labs' solutions, which the mixed lab keeps as they are;
/// `pub struct Lab;` is a lab with no such field.
#[macro_export]
macro_rules! lab {
    ($(#[$m:meta])* pub struct $lab:ident; $($info:tt)*) => {
        $crate::lab! { $(#[$m])* pub struct $lab {} $($info)* }
    };
    ($(#[$m:meta])* pub struct $lab:ident $fields:tt
     info: $name:literal, $title:literal, $slides:literal, $scenes:expr;
     probes: $probes:path;
     $(bench: $bench:path;)?
     scenes: $sw:expr, $named:path, $first:expr;) => {
        $crate::lab! {
            $(#[$m])* pub struct $lab $fields
            info: $name, $title, $slides, $scenes;
            probes: $probes;
            render: |lab: &Self, gl: &$crate::Context, side, scene: &str, size| {
                use $crate::envmap::window::{Code, SceneWindow};
                let code = Code::render(&lab.tasks, side, lab.glsl(side));
                ($sw)(lab).picture(gl, code, $named, (scene, size))
            };
            $(bench: $bench;)?
            window: |lab: &Self, side| {
                let sides = lab.tasks.shown(side, INFO.name);
                $crate::envmap::window::scene_window(INFO, side, sides, ($sw)(lab), $named, $first)
            };
        }
    };
    ($(#[$m:meta])* pub struct $lab:ident { $($(#[$fm:meta])* $field:ident: $tr:path),* $(,)? }
     info: $name:literal, $title:literal, $slides:literal, $scenes:expr
         $(, truth: [$($truth:literal),* $(,)?])?;
     probes: $probes:path;
     $(render: $render:expr;)?
     $(bench: $bench:path;)?
     $(window: $window:expr;)?) => {
        /// The lab as `labs list` shows it: its name, title, slides and scenes.
        pub const INFO: $crate::lab::Info = $crate::lab::Info {
            name: $name,
            title: $title,
            slides: $slides,
            scenes: &$scenes,
            truth_scenes: &[$($($truth),*)?],
        };

        $(#[$m])*
        pub struct $lab<'a> {
            /// The student's tasks and the solution's.
            pub tasks: $crate::lab::Sides<'a, dyn Tasks + 'a>,
            $($(#[$fm])* pub $field: &'a dyn $tr,)*
        }

        impl $crate::lab::Declared for $lab<'_> {
            fn info(&self) -> $crate::lab::Info {
                INFO
            }

            fn rust_tasks(&self) -> &'static [(&'static str, bool)] {
                RUST_TASKS
            }

            fn rust_arguments(&self) -> $crate::lab::mixed::Arguments {
                rust_arguments()
            }

            fn fixing(
                &self,
                task: &str,
                change: $crate::lab::mixed::Change,
                then: &mut dyn FnMut(&dyn $crate::lab::Lab),
            ) {
                let f = $crate::lab::mixed::Fixed {
                    side: self.tasks.solution,
                    task,
                    change,
                };
                then(&$lab {
                    tasks: $crate::lab::Sides {
                        exercise: &f,
                        solution: self.tasks.solution,
                    },
                    $($field: self.$field),*
                })
            }

            fn mixing(&self, exercise: &[&str], then: &mut dyn FnMut(&dyn $crate::lab::Lab)) {
                let m = $crate::lab::Mixed {
                    side: self.tasks.exercise,
                    solution: self.tasks.solution,
                    own: exercise,
                };
                then(&$lab {
                    tasks: $crate::lab::Sides {
                        exercise: &m,
                        solution: self.tasks.solution,
                    },
                    $($field: self.$field),*
                })
            }
        }

        impl $crate::lab::Lab for $lab<'_> {
            fn probes(&self) -> Vec<$crate::lab::Probe<'_>> {
                $probes(self)
            }
            $(
            fn render(
                &self,
                gl: &$crate::Context,
                side: $crate::lab::Side,
                scene: &str,
                size: (u32, u32),
            ) -> $crate::lab::Rendered {
                ($render)(self, gl, side, scene, size)
            }
            )?
            $(
            // The benchmarks measure against the trusted side's truths.
            #[cfg(feature = "truth")]
            fn bench(&self, gl: &$crate::Context, out: &std::path::Path) -> $crate::Result<()> {
                $bench(self, gl, out)
            }
            )?
            $(
            fn window(&self, side: $crate::lab::Side) -> $crate::Result<()> {
                ($window)(self, side)
            }
            )?
        }
    };
}

/// The task names of a `RUST_TASKS` list (its methods but the given ones).
pub fn names(rust_tasks: &[(&'static str, bool)]) -> Vec<&'static str> {
    rust_tasks
        .iter()
        .filter(|(_, given)| !given)
        .map(|(name, _)| *name)
        .collect()
}
