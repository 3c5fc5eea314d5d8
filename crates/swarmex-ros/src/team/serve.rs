//! A simulated robot's `NavigateToPose` server: goals accepted (or rejected off the map), preempted as
//! Nav2 does (the old goal aborted), cancelled, ended; results answered when asked, before or after.

use super::{RobotReport, Served, TeamSetup};
use crate::msgs::{NavigateResult, PoseStamped};
use ros2_client::action::{GetResultResponse, SendGoalResponse};
use ros2_client::action_msgs::{
    CancelGoalResponse, CancelGoalResponseEnum, GoalId, GoalInfo, GoalStatus, GoalStatusArray,
    GoalStatusEnum,
};
use ros2_client::builtin_interfaces::Time;

pub(super) fn key(goal: &GoalId) -> String {
    serde_json::to_string(goal).expect("a goal id serialises")
}

/// Answers robot `r`'s action requests: new goals, result requests, cancels.
pub(super) fn serve(
    r: usize,
    setup: &mut TeamSetup,
    served: &mut Served,
    report: &mut RobotReport,
) {
    while let Ok(Some((request, goal))) = served.server.receive_goal() {
        report.goals += 1;
        let target = goal_cell(setup, &goal.goal.pose);
        let response = SendGoalResponse {
            accepted: target.is_some(),
            stamp: Time::now(),
        };
        let _ = served.server.send_goal_response(request, response);
        let Some(target) = target else {
            report.rejected += 1;
            served
                .ended
                .insert(key(&goal.goal_id), GoalStatusEnum::Aborted);
            continue;
        };
        if served.active.is_some() {
            // Nav2 aborts the goal a new one preempts.
            report.preempted += 1;
            finish(served, GoalStatusEnum::Aborted);
        }
        served.active = Some((goal.goal_id, Time::now()));
        if setup.world.set_goal(r, target).is_none() {
            report.aborted += 1;
            finish(served, GoalStatusEnum::Aborted);
        }
    }
    while let Ok(Some((request, asked))) = served.server.receive_result_request() {
        served.waiting.push((request, asked.goal_id));
    }
    while let Ok(Some((request, cancel))) = served.server.receive_cancel_request() {
        // The request's goal id is read through its serialised form (ros2-client keeps it private).
        let asked = serde_json::to_value(&cancel).ok();
        let asked_id = asked
            .as_ref()
            .and_then(|v| v.get("goal_info")?.get("goal_id").cloned());
        let zero = asked_id.as_ref().is_some_and(|id| {
            id.to_string()
                .chars()
                .all(|c| !c.is_ascii_digit() || c == '0')
        });
        let matches = served.active.is_some_and(|(id, _)| {
            zero || asked_id
                .as_ref()
                .is_some_and(|a| serde_json::to_value(id).ok().as_ref() == Some(a))
        });
        let response = if matches {
            let (id, stamp) = served.active.expect("matched an active goal");
            report.canceled += 1;
            setup.world.robots[r].goal = None;
            finish(served, GoalStatusEnum::Canceled);
            CancelGoalResponse {
                return_code: CancelGoalResponseEnum::None,
                goals_canceling: vec![GoalInfo { goal_id: id, stamp }],
            }
        } else {
            CancelGoalResponse {
                return_code: CancelGoalResponseEnum::UnknownGoal,
                goals_canceling: Vec::new(),
            }
        };
        let _ = served.server.send_cancel_response(request, response);
    }
    answer_results(served);
}

/// Ends the active goal so, and answers whoever waits for it.
pub(super) fn finish(served: &mut Served, status: GoalStatusEnum) {
    if let Some((id, stamp)) = served.active.take() {
        served.ended.insert(key(&id), status);
        let _ = served.server.send_goal_statuses(GoalStatusArray {
            status_list: vec![GoalStatus {
                goal_info: GoalInfo { goal_id: id, stamp },
                status,
            }],
        });
    }
    answer_results(served);
}

pub(super) fn answer_results(served: &mut Served) {
    let mut still = Vec::new();
    for (request, goal) in std::mem::take(&mut served.waiting) {
        match served.ended.get(&key(&goal)) {
            Some(&status) => {
                let result = NavigateResult {
                    error_code: if status == GoalStatusEnum::Succeeded {
                        0
                    } else {
                        9000
                    },
                    error_msg: String::new(),
                };
                let _ = served
                    .server
                    .send_result(request, GetResultResponse { status, result });
            }
            None => still.push((request, goal)),
        }
    }
    served.waiting = still;
}

/// The cell a goal pose names, if it is in `map` (or unnamed), finite and on the grid.
fn goal_cell(setup: &TeamSetup, pose: &PoseStamped) -> Option<usize> {
    let frame = crate::frames::frame_name(&pose.header.frame_id);
    let p = &pose.pose.position;
    if !(frame.is_empty() || frame == "map") || !p.x.is_finite() || !p.y.is_finite() {
        return None;
    }
    setup.placement.cell_in(&setup.world.truth, p.x, p.y)
}
