//! The labs of the course, one row each: the one table the `labs` command, the
//! grader, the submission builder, the launcher and the tests take them from
//! (after wgpu's `EXAMPLES`). A lab added to the course adds its row here.

use framework::lab::{Info, Lab, Sides};
use framework::labs::{
    dynamic_reflections as dr, environment_mapping as em, glossy_reflections as gr,
};
use framework::labs::{normal_map_generation as nmg, normal_mapping as nm};
use framework::labs::{planar_mirror as pm, refraction as rf, relief_mapping as rm};

/// Every implemented lab, in the order of the slides.
pub static LABS: &[&dyn Lab] = &[
    &nm::NormalMapping {
        tasks: Sides {
            exercise: &normal_mapping_exercise::Exercise,
            solution: &normal_mapping_solution::Solution,
        },
    },
    &NORMAL_MAP_GENERATION,
    &rm::ReliefMapping {
        tasks: Sides {
            exercise: &relief_mapping_exercise::Exercise,
            solution: &relief_mapping_solution::Solution,
        },
        // The curved scenes' tangent frames are the normal_mapping lab's solution's.
        frames: &normal_mapping_solution::Solution,
    },
    &pm::PlanarMirror {
        tasks: Sides {
            exercise: &planar_mirror_exercise::Exercise,
            solution: &planar_mirror_solution::Solution,
        },
    },
    &em::EnvironmentMapping {
        tasks: Sides {
            exercise: &environment_mapping_exercise::Exercise,
            solution: &environment_mapping_solution::Solution,
        },
    },
    &dr::DynamicReflections {
        tasks: Sides {
            exercise: &dynamic_reflections_exercise::Exercise,
            solution: &dynamic_reflections_solution::Solution,
        },
        // The distant environment's cube map is the environment_mapping lab's solution's.
        environment: &environment_mapping_solution::Solution,
    },
    &rf::Refraction {
        tasks: Sides {
            exercise: &refraction_exercise::Exercise,
            solution: &refraction_solution::Solution,
        },
        // The environment's cube map is the environment_mapping lab's solution's.
        environment: &environment_mapping_solution::Solution,
    },
    &gr::GlossyReflections {
        tasks: Sides {
            exercise: &glossy_reflections_exercise::Exercise,
            solution: &glossy_reflections_solution::Solution,
        },
        // The source cube map's upload is the environment_mapping lab's solution's.
        environment: &environment_mapping_solution::Solution,
    },
];

/// Named apart for `labs normal-map` and `labs bake`, which run its tasks on a
/// user's own files.
pub static NORMAL_MAP_GENERATION: nmg::NormalMapGeneration = nmg::NormalMapGeneration {
    tasks: Sides {
        exercise: &normal_map_generation_exercise::Exercise,
        solution: &normal_map_generation_solution::Solution,
    },
    // Its low-poly meshes' tangent frames are the normal_mapping lab's solution's.
    frames: &normal_mapping_solution::Solution,
};

/// The lab named `name`, or a message that says why there is none.
pub fn find(name: &str) -> Result<&'static dyn Lab, String> {
    labs_cli::find_in(LABS, name)
}

/// Every lab of the course in the order of the slides, and whether it is implemented.
pub fn all() -> impl Iterator<Item = (Info, bool)> {
    labs_cli::all_of(LABS)
}

/// The course as the command line takes it.
pub fn course() -> labs_cli::Course {
    labs_cli::Course {
        labs: LABS,
        normal_map_generation: &NORMAL_MAP_GENERATION,
        edition: false,
    }
}
