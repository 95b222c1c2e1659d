"""The element library: element types with their ports, parameters and causality rules, and the module types (RigidBody, CompliantJoint) built from them."""
