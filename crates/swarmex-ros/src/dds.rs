//! What the coordinator and the simulated team share of DDS: the participant (its domain and the
//! interfaces it may use), the QoS of each kind of topic, and topics, publishers and subscriptions by
//! their ROS names.

use crate::msgs::Typed;
use ros2_client::action::{ActionClientQosPolicies, ActionServerQosPolicies};
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{Context, Name, Node, NodeName, NodeOptions, QosProfile};
use rustdds::DomainParticipantBuilder;
use std::net::IpAddr;
use std::time::Duration;
use thiserror::Error;

/// Why DDS could not be set up.
#[derive(Debug, Error)]
pub enum DdsError {
    /// The participant, a node, topic, reader or writer could not be made.
    #[error("DDS: cannot create {what}: {why}")]
    Create {
        /// What.
        what: String,
        /// Why, as RustDDS says.
        why: String,
    },
    /// A ROS name that ROS would refuse.
    #[error("{name:?} is not a ROS name: {why}")]
    Name {
        /// The name.
        name: String,
        /// Why.
        why: String,
    },
}

/// Where the node talks: its DDS domain (`ROS_DOMAIN_ID`) and, if given, the only interfaces (by
/// address) it sends and listens on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Network {
    /// The domain, 0-232.
    pub domain_id: u16,
    /// The interfaces' addresses; empty for all.
    pub interfaces: Vec<IpAddr>,
}

/// A ROS node on its own DDS participant.
pub fn node(network: &Network, name: &str) -> Result<Node, DdsError> {
    let create = |what: &str, why: String| DdsError::Create {
        what: what.into(),
        why,
    };
    let mut builder = DomainParticipantBuilder::new(network.domain_id);
    if !network.interfaces.is_empty() {
        builder = builder.with_only_networks(network.interfaces.iter().copied());
    }
    let participant = builder
        .build()
        .map_err(|e| create("the DDS participant", e.to_string()))?;
    let context = Context::from_domain_participant(participant)
        .map_err(|e| create("the ROS context", e.to_string()))?;
    let node_name = NodeName::new("/", name).map_err(|e| DdsError::Name {
        name: name.into(),
        why: format!("{e:?}"),
    })?;
    context
        .new_node(node_name, NodeOptions::new().enable_rosout(true))
        .map_err(|e| create(&format!("node {name}"), format!("{e:?}")))
}

/// A ROS name from a path: `/robot1/map`, or `map` (taken from the root).
pub fn name(path: &str) -> Result<Name, DdsError> {
    let trimmed = path.trim_start_matches('/');
    let (namespace, base) = match trimmed.rsplit_once('/') {
        Some((ns, base)) => (format!("/{ns}"), base),
        None => ("/".to_string(), trimmed),
    };
    Name::new(&namespace, base).map_err(|e| DdsError::Name {
        name: path.into(),
        why: format!("{e:?}"),
    })
}

/// The QoS of each kind of topic, as ROS 2's own nodes use them.
pub mod qos {
    use super::*;

    fn reliable(depth: usize, durability: Durability) -> QosProfile {
        QosProfile::publisher_default()
            .reliability(Reliability::Reliable {
                when_full: WhenFull::DEFAULT,
            })
            .durability(durability)
            .history(History::KeepLast { depth })
    }

    /// Maps (map_server, slam_toolbox, Cartographer): reliable, transient local, the last one.
    pub fn map() -> QosProfile {
        reliable(1, Durability::TransientLocal)
    }

    /// Map updates, `/tf`, goals to advise, markers, status, resume: reliable, volatile.
    pub fn stream() -> QosProfile {
        reliable(100, Durability::Volatile)
    }

    /// `/tf_static`: reliable, transient local (tf2's static broadcaster keeps every transform).
    pub fn tf_static() -> QosProfile {
        reliable(100, Durability::TransientLocal)
    }

    /// Actions as rclcpp sets them: services and feedback volatile, status transient local.
    pub fn action_client() -> ActionClientQosPolicies {
        let service = reliable(10, Durability::Volatile);
        ActionClientQosPolicies {
            goal_service: service.clone(),
            result_service: service.clone(),
            cancel_service: service,
            feedback_subscription: reliable(10, Durability::Volatile),
            status_subscription: reliable(1, Durability::TransientLocal),
        }
    }

    /// The server side of [`action_client`].
    pub fn action_server() -> ActionServerQosPolicies {
        let service = reliable(10, Durability::Volatile);
        ActionServerQosPolicies {
            goal_service: service.clone(),
            result_service: service.clone(),
            cancel_service: service,
            feedback_publisher: reliable(10, Durability::Volatile),
            status_publisher: reliable(1, Durability::TransientLocal),
        }
    }
}

/// A creation error, as RustDDS or ros2-client gave it.
fn failed(what: String, why: impl std::fmt::Debug) -> DdsError {
    DdsError::Create {
        what,
        why: format!("{why:?}"),
    }
}

/// The topic of `T` on `path`.
fn topic<T: Typed>(node: &Node, path: &str, qos: &QosProfile) -> Result<rustdds::Topic, DdsError> {
    node.create_topic(&name(path)?, T::type_name(), qos)
        .map_err(|e| failed(format!("topic {path}"), e))
}

/// A publisher of `T` on `path`.
pub fn publisher<T: Typed + serde::Serialize>(
    node: &mut Node,
    path: &str,
    qos: QosProfile,
) -> Result<ros2_client::Publisher<T>, DdsError> {
    let topic = topic::<T>(node, path, &qos)?;
    node.create_publisher(&topic, None)
        .map_err(|e| failed(format!("a publisher on {path}"), e))
}

/// A subscription to `T` on `path`.
pub fn subscription<T: Typed + for<'de> serde::Deserialize<'de>>(
    node: &mut Node,
    path: &str,
    qos: QosProfile,
) -> Result<ros2_client::Subscription<T>, DdsError> {
    let topic = topic::<T>(node, path, &qos)?;
    node.create_subscription(&topic, None)
        .map_err(|e| failed(format!("a subscription to {path}"), e))
}

/// Takes every message waiting on `sub`; a message that cannot be decoded is counted in `bad`, not
/// taken.
pub fn drain<T>(sub: &ros2_client::Subscription<T>, bad: &mut Vec<String>, mut each: impl FnMut(T))
where
    T: for<'de> serde::Deserialize<'de> + 'static,
{
    loop {
        match sub.take() {
            Ok(Some((msg, _))) => each(msg),
            Ok(None) => break,
            Err(e) => {
                bad.push(format!("{e:?}"));
                // A reader error is per sample; stop after a few so a flood cannot hold the loop.
                if bad.len() > 100 {
                    break;
                }
            }
        }
    }
}

/// How long the loops sleep between rounds.
pub const ROUND: Duration = Duration::from_millis(5);
