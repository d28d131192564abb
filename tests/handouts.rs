//! Every handout carries the table of its lab's tests as the grader declares
//! them: each task with its own tests, each end-to-end test with the tasks it
//! needs. `LABS_GOLDEN_WRITE=1` writes the tables in (review the diff).

use framework::lab::handout::{tests_table, BEGIN, END};

#[test]
fn each_handout_has_the_table_of_its_tests() {
    let mut stale = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        let path = framework::assets::root().join(format!("docs/labs/{name}.md"));
        let text = std::fs::read_to_string(&path).unwrap();
        let (Some(a), Some(b)) = (text.find(BEGIN), text.find(END)) else {
            stale.push(format!(
                "{}: no tests table (between `{BEGIN}` and `{END}`)",
                path.display()
            ));
            continue;
        };
        let (now, want) = (&text[a..b + END.len()], tests_table(lab));
        if now == want {
            continue;
        }
        if std::env::var_os("LABS_GOLDEN_WRITE").is_some() {
            let new = format!("{}{want}{}", &text[..a], &text[b + END.len()..]);
            std::fs::write(&path, new).unwrap();
        } else {
            stale.push(format!(
                "{}: the tests table differs from the grader's; it should read:\n{want}",
                path.display()
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "{} of {} handouts:\n{}",
        stale.len(),
        labs::LABS.len(),
        stale.join("\n\n")
    );
}
