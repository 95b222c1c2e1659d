/**
 * GENERATED FILE: do not edit. The API's types, generated from the backend's OpenAPI schema
 * by frontend/scripts/gen-api.mjs (openapi-typescript). Regenerate with `npm run gen:api`;
 * src/api/schema.test.ts fails when this file and the backend drift apart.
 */

export interface paths {
    "/api/analyze": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Analyse a model
         * @description Causality per bond (the end bearing the stroke), the ordered SCAP steps with reasons, the
         *     states, the state equations in LaTeX and the diagnostics.
         *
         *     A well-formed graph always answers 200, with ``ok: false`` and diagnostics when causality
         *     cannot be completed (a causal conflict): the strokes that could be placed are still given.
         *     A malformed model (unknown element type, broken bond, bad expression) answers 422 naming the
         *     element, bond and field. The analysis is cached by the model's topology.
         */
        post: operations["analyze_model_api_analyze_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/elements": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * List the element types
         * @description Every element type, in palette order: its ports, its parameters with units and defaults,
         *     and its causality rule. The editor builds its palette and parameter forms from this.
         */
        get: operations["list_elements_api_elements_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/health": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Is the service up? */
        get: operations["health_api_health_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/library": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * List the library models
         * @description The models of the library, sorted by name.
         */
        get: operations["list_library_api_library_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/library/{name}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * Open a library model
         * @description The model document of a library model, by name (as listed).
         */
        get: operations["open_library_model_api_library__name__get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/models": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * List saved models
         * @description Saved models, latest change first (or the models in the trash).
         */
        get: operations["list_models_api_models_get"];
        put?: never;
        /**
         * Save a new model
         * @description Validate the document and save it as revision 1 of a new model.
         */
        post: operations["create_model_api_models_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/models/{model_id}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * Open a saved model
         * @description The latest revision of a saved model (404 when it is unknown or in the trash).
         */
        get: operations["open_model_api_models__model_id__get"];
        /**
         * Save a new revision
         * @description Save the document as the next revision; earlier revisions stay as they were.
         */
        put: operations["save_model_api_models__model_id__put"];
        post?: never;
        /**
         * Move a model to the trash
         * @description Soft delete: the model leaves the list and can be restored for ``BONDSTUDIO_TRASH_DAYS`` days.
         */
        delete: operations["delete_model_api_models__model_id__delete"];
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/models/{model_id}/restore": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Restore a model from the trash */
        post: operations["restore_model_api_models__model_id__restore_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/models/{model_id}/revisions": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * List a model's revisions
         * @description Every revision, oldest first (also of a model in the trash).
         */
        get: operations["list_revisions_api_models__model_id__revisions_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/models/{model_id}/revisions/{number}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * Open one revision
         * @description Any revision of a saved model, by number (also of a model in the trash).
         */
        get: operations["open_revision_api_models__model_id__revisions__number__get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/power": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Power and energy transactions of a simulation
         * @description Simulate as ``POST /api/simulate`` does (same body, limits and budget) and answer the power
         *     view: what the sources put in, what non-conservative two-ports (an NCTF's external supply)
         *     draw from outside, the rate of change of each storage element's energy and each resistor's
         *     loss, over time and as a table of energies over the run, with the balance error.
         *
         *     The solver integrates the energy through every source, resistor and NCTF alongside the
         *     states, so the balance closes to the solver's tolerance (``totals.relative_error``).
         */
        post: operations["power_api_power_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/simulate": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Simulate a model
         * @description Integrate the model with the given parameter overrides and settings (defaults: the
         *     model's own). The analysis is cached by topology, so a request that only changes
         *     parameters re-integrates without re-deriving. A simulation that runs past the wall-clock
         *     budget (``BONDSTUDIO_TIME_BUDGET``) is stopped and reported (422, code ``time-budget``).
         */
        post: operations["simulate_model_api_simulate_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/studies": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Start a parameter study
         * @description Run the model over a grid of one or two parameters (axes given as ``values`` or as
         *     ``start``, ``stop``, ``count``), taking one measure of each run (see ``GET
         *     /api/studies/measures``). The study is checked at once; the runs then go to a process pool
         *     in the background. Follow it with ``GET /api/studies/{id}`` or the WebSocket
         *     ``/api/studies/{id}/progress``.
         *
         *     Limits: at most ``BONDSTUDIO_MAX_STUDY_RUNS`` points in the grid, each run within the
         *     simulation limits and time budget; ``BONDSTUDIO_MAX_STUDIES`` studies run at once and as
         *     many more may wait (beyond that: 503).
         */
        post: operations["start_study_api_studies_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/studies/{study_id}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * A study: how far it has come, and its result
         * @description ``status`` (queued, running, done, failed, cancelled), runs ``done`` of ``total``; the
         *     ``result`` once the study is done (with what had run when it was cancelled).
         */
        get: operations["get_study_api_studies__study_id__get"];
        put?: never;
        post?: never;
        /**
         * Cancel a study
         * @description Runs that have not started are dropped; running ones finish. A finished study is left as it is.
         */
        delete: operations["cancel_study_api_studies__study_id__delete"];
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/studies/measures": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * The measures a study can take of each run
         * @description Every kind of measure, what it measures and the fields of ``measure`` it needs.
         */
        get: operations["list_measures_api_studies_measures_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/viewer/{session}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * The 3D view's playback state
         * @description Where the session's playback is: poll it (or read ``/events``) to move the plot cursor.
         */
        get: operations["get_state_api_viewer__session__get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/viewer/{session}/events": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * The playback state as server-sent events
         * @description One ``data:`` line of the state (as ``GET /api/viewer/{session}``) whenever it changes, at
         *     most ten a second: the editor moves its plot cursor while the 3D view plays.
         */
        get: operations["state_events_api_viewer__session__events_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/viewer/{session}/export": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * Export the animation
         * @description The session's animation baked into a file viser plays back on its own: a ``.viser``
         *     recording (for viser's player) or a self-contained HTML page for a course web site.
         */
        get: operations["export_api_viewer__session__export_get"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/viewer/{session}/playback": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Play or pause the 3D view */
        post: operations["set_playback_api_viewer__session__playback_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/viewer/{session}/result": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Show a result in the 3D view
         * @description Give the session's 3D view a new result: every browser showing the session redraws at once
         *     and keeps its playback time. Without ``result`` the model is simulated here first (with
         *     ``parameters``, ``t_end``, ``points``); a scene expression that names no series of the
         *     result, or a model without a ``scene``, is a 422 naming the field.
         */
        post: operations["show_result_api_viewer__session__result_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/viewer/{session}/time": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Scrub the 3D view
         * @description Show the session at ``time`` (the plot's cursor moved); pauses unless ``playing``.
         */
        post: operations["set_time_api_viewer__session__time_post"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
}
export type webhooks = Record<string, never>;
export interface components {
    schemas: {
        /**
         * AnalyzeRequest
         * @example {
         *       "model": {
         *         "bonds": [
         *           {
         *             "from": "F",
         *             "id": "b1",
         *             "to": "J"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b2",
         *             "to": "M"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b3",
         *             "to": "K"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b4",
         *             "to": "D"
         *           }
         *         ],
         *         "elements": [
         *           {
         *             "id": "F",
         *             "parameters": {
         *               "effort": "sin(10*t)"
         *             },
         *             "type": "Se"
         *           },
         *           {
         *             "id": "J",
         *             "type": "1"
         *           },
         *           {
         *             "id": "M",
         *             "parameters": {
         *               "inertance": "m"
         *             },
         *             "type": "I"
         *           },
         *           {
         *             "id": "K",
         *             "parameters": {
         *               "stiffness": "k"
         *             },
         *             "type": "C"
         *           },
         *           {
         *             "id": "D",
         *             "parameters": {
         *               "resistance": "b"
         *             },
         *             "type": "R"
         *           }
         *         ],
         *         "format": "bondstudio-model",
         *         "name": "Driven mass-spring-damper",
         *         "parameters": {
         *           "b": {
         *             "unit": "N s/m",
         *             "value": 2
         *           },
         *           "k": {
         *             "unit": "N/m",
         *             "value": 100
         *           },
         *           "m": {
         *             "unit": "kg",
         *             "value": 1
         *           }
         *         },
         *         "version": 1
         *       }
         *     }
         */
        AnalyzeRequest: {
            /**
             * Model
             * @description A model document (format bondstudio-model); older versions are migrated.
             */
            model: components["schemas"]["ModelDocument"];
        };
        /**
         * AnalyzeResponse
         * @description Causality, the SCAP steps, the state equations and the diagnostics of a model.
         */
        AnalyzeResponse: {
            /**
             * Causality
             * @description Bond id -> the end bearing the causal stroke.
             */
            causality: {
                [key: string]: "from" | "to";
            };
            /**
             * Definitions
             * @description Auxiliary variables the equations use, in LaTeX.
             */
            definitions: components["schemas"]["Definition"][];
            /** Diagnostics */
            diagnostics: components["schemas"]["Diagnostic"][];
            /**
             * Equations
             * @description State equations in LaTeX, one per state.
             */
            equations: components["schemas"]["Equation"][];
            /**
             * Ok
             * @description True when the model can be simulated.
             */
            ok: boolean;
            /** States */
            states: components["schemas"]["StateInfo"][];
            /** Steps */
            steps: components["schemas"]["CausalStep"][];
            /**
             * Storage
             * @description Storage element id -> its causality.
             */
            storage?: {
                [key: string]: "integral" | "derivative";
            };
        } & {
            [key: string]: unknown;
        };
        /**
         * AxisIn
         * @description One axis of a study's grid: a parameter and its values, listed or as a range.
         */
        AxisIn: {
            /**
             * Count
             * @description Number of values from start to stop, both included.
             */
            count?: number | null;
            /**
             * Parameter
             * @description A parameter of the model.
             */
            parameter: string;
            /**
             * Spacing
             * @description log: evenly spaced in log10 (start, stop > 0).
             * @default linear
             * @enum {string}
             */
            spacing: "linear" | "log";
            /** Start */
            start?: number | null;
            /** Stop */
            stop?: number | null;
            /**
             * Values
             * @description The values, in order; or give start, stop and count.
             */
            values?: number[] | null;
        };
        /**
         * Bond
         * @description A power bond. Its direction is the direction of positive power: ``from`` gives, ``to`` takes.
         */
        Bond: {
            /**
             * Dimension
             * @description 1 for a scalar bond; n for a vector bond (multibond) of n scalar bonds, power e^T f.
             * @default 1
             */
            dimension: number;
            /**
             * From
             * @description Element that gives power (tail of the half-arrow).
             */
            from: string;
            /**
             * From Port
             * @description Port of a two-port element or module at the tail, e.g. 'p1'.
             */
            from_port?: string | null;
            /**
             * Id
             * @description A name usable in expressions: a letter or _, then letters, digits or _.
             */
            id: string;
            /**
             * To
             * @description Element that takes power (head of the half-arrow).
             */
            to: string;
            /**
             * To Port
             * @description Port of a two-port element or module at the head, e.g. 'p2'.
             */
            to_port?: string | null;
        };
        /**
         * Box
         * @description A box of ``size`` (x, y, z) centred at ``center`` of its link's frame.
         */
        Box: {
            /**
             * Center
             * @default [
             *       0,
             *       0,
             *       0
             *     ]
             */
            center: [
                number,
                number,
                number
            ];
            /**
             * Color
             * @description '#rrggbb'
             * @default #e0bfa0
             */
            color: string;
            /**
             * @description discriminator enum property added by openapi-typescript
             * @enum {string}
             */
            kind: "box";
            /** Opacity */
            opacity?: number | null;
            /** Size */
            size: [
                number,
                number,
                number
            ];
        };
        /**
         * Camera
         * @description Where the 3D view looks from at first.
         */
        Camera: {
            /**
             * Look At
             * @default [
             *       0,
             *       0,
             *       0
             *     ]
             */
            look_at: [
                number,
                number,
                number
            ];
            /** Position */
            position: [
                number,
                number,
                number
            ];
            /**
             * Up
             * @default [
             *       0,
             *       0,
             *       1
             *     ]
             */
            up: [
                number,
                number,
                number
            ];
        };
        /**
         * CausalStep
         * @description One step of the sequential causality assignment procedure (SCAP), in order.
         */
        CausalStep: {
            /** Bonds */
            bonds?: components["schemas"]["StepBond"][];
            /** Element */
            element?: string | null;
            /** Index */
            index: number;
            /** Reason */
            reason: string;
            /**
             * Rule
             * @description e.g. 'source', 'storage-integral', 'storage-derivative', 'resistor'.
             */
            rule: string;
        } & {
            [key: string]: unknown;
        };
        /**
         * CreateModel
         * @description Save a new model.
         */
        CreateModel: {
            /**
             * Message
             * @description What this revision changes.
             * @default
             */
            message: string;
            /**
             * Model
             * @description A model document (format bondstudio-model); older versions are migrated.
             */
            model: components["schemas"]["ModelDocument"];
            /**
             * Name
             * @description Defaults to the document's name.
             */
            name?: string | null;
        };
        /**
         * Cylinder
         * @description A cylinder (a phalanx, a pin) from ``start`` to ``end`` in its link's frame.
         */
        Cylinder: {
            /**
             * Color
             * @description '#rrggbb'
             * @default #e0bfa0
             */
            color: string;
            /** End */
            end: [
                number,
                number,
                number
            ];
            /**
             * @description discriminator enum property added by openapi-typescript
             * @enum {string}
             */
            kind: "cylinder";
            /** Opacity */
            opacity?: number | null;
            /** Radius */
            radius: number;
            /** Start */
            start: [
                number,
                number,
                number
            ];
        };
        /** Definition */
        Definition: {
            /** Latex */
            latex: string;
            /** Name */
            name: string;
        } & {
            [key: string]: unknown;
        };
        /**
         * Diagnostic
         * @description A problem or remark about the model; fields are paths in the document (``elements[2].type``).
         */
        Diagnostic: {
            /** Bonds */
            bonds?: string[];
            /** Code */
            code: string;
            /** Elements */
            elements?: string[];
            /** Field */
            field?: string | null;
            /** Hint */
            hint?: string | null;
            /** Message */
            message: string;
            /**
             * Severity
             * @default error
             * @enum {string}
             */
            severity: "error" | "warning" | "info";
        } & {
            [key: string]: unknown;
        };
        /**
         * Element
         * @description One bond-graph element: a source, a storage, a resistor, a two-port or a junction.
         */
        Element: {
            /**
             * Description
             * @default
             */
            description: string;
            /**
             * Id
             * @description A name usable in expressions: a letter or _, then letters, digits or _.
             */
            id: string;
            /**
             * Initial
             * @description Initial state of a storage element: momentum p of an I, displacement q of a C (a vector on a vector bond).
             */
            initial?: number | string | (number | string)[] | null;
            /**
             * Label
             * @description Text shown after the type on the canvas, e.g. 'JA' in 'I: JA'.
             */
            label?: string | null;
            /**
             * Module
             * @description For type 'module': the name of a submodel in 'modules'.
             */
            module?: string | null;
            /**
             * Parameters
             * @description Values of the element type's parameters and laws, each a number or an expression (on a vector bond also a vector or a matrix, as a list of rows).
             */
            parameters?: {
                [key: string]: number | string | (number | string)[] | (number | string)[][];
            };
            /**
             * Points
             * @description For a RigidBody: the points (body frame, from the centre of mass) where forces act; each becomes a port of dimension 3.
             */
            points?: {
                [key: string]: (number | string)[];
            } | null;
            /**
             * Type
             * @description An element type of the library: Se, Sf, I, C, R, TF, GY, MTF, MGY, NCTF, 0, 1.
             */
            type: string;
        };
        /** ElementType */
        ElementType: {
            /**
             * Category
             * @enum {string}
             */
            category: "source" | "storage" | "resistor" | "two-port" | "junction";
            /**
             * Causality
             * @enum {string}
             */
            causality: "fixed-effort" | "fixed-flow" | "preferred-integral" | "indifferent" | "transformer" | "gyrator" | "common-effort" | "common-flow";
            /** Causality Description */
            causality_description: string;
            /** Description */
            description: string;
            /**
             * Max Bonds
             * @default 1
             */
            max_bonds: number | null;
            /**
             * Min Bonds
             * @default 1
             */
            min_bonds: number;
            /**
             * Modulated
             * @default false
             */
            modulated: boolean;
            /** Name */
            name: string;
            /**
             * Parameters
             * @default []
             */
            parameters: components["schemas"]["ParameterSpec"][];
            /**
             * Ports
             * @default [
             *       "p"
             *     ]
             */
            ports: string[];
            /** State */
            state?: string | null;
            /** Type */
            type: string;
        };
        /** Equation */
        Equation: {
            /** Latex */
            latex: string;
            /** State */
            state: string;
        } & {
            [key: string]: unknown;
        };
        /**
         * ErrorBody
         * @description The body of every error answer.
         */
        ErrorBody: {
            /** Detail */
            detail: components["schemas"]["Problem"][];
        };
        /** Health */
        Health: {
            /**
             * Library
             * @description Number of library models.
             */
            library: number;
            /** Ok */
            ok: boolean;
            /** Store */
            store: string;
            /** Version */
            version: string;
        };
        /**
         * Joint
         * @description A revolute joint: the link turns by ``angle`` (rad) about ``axis`` through ``origin``.
         *
         *     ``origin`` and ``axis`` are in the parent's frame; the link's own frame has its origin at the
         *     joint, and its shapes are drawn as at angle 0.
         */
        Joint: {
            /**
             * Angle
             * @description Joint angle in rad, e.g. 'thetaA' or 'pi - thetaA'.
             */
            angle: string;
            /**
             * Axis
             * @description Direction of the joint axis (right-hand rule for positive angles).
             */
            axis: [
                number,
                number,
                number
            ];
            /**
             * Label
             * @description Name of the joint shown by its axis, e.g. 'I3'.
             */
            label?: string | null;
            /**
             * Origin
             * @default [
             *       0,
             *       0,
             *       0
             *     ]
             */
            origin: [
                number,
                number,
                number
            ];
        };
        /**
         * LibraryEntry
         * @description A model of the library, as listed.
         */
        LibraryEntry: {
            /** Bonds */
            bonds: number;
            /** Description */
            description: string;
            /** Elements */
            elements: number;
            /**
             * Name
             * @description Name to open it by: GET /api/library/{name}.
             */
            name: string;
            /** Parameters */
            parameters: number;
            /** Title */
            title: string;
        };
        /**
         * Link
         * @description A rigid link of the mechanism, drawn by its shapes.
         */
        Link: {
            /** Id */
            id: string;
            joint?: components["schemas"]["Joint"] | null;
            /** Label */
            label?: string | null;
            /**
             * Offset
             * @description Origin of a fixed link in its parent's frame.
             * @default [
             *       0,
             *       0,
             *       0
             *     ]
             */
            offset: [
                number,
                number,
                number
            ];
            /**
             * Parent
             * @description Link this one hangs from; null: the ground.
             */
            parent?: string | null;
            pose?: components["schemas"]["Pose"] | null;
            /** Shapes */
            shapes?: (components["schemas"]["Box"] | components["schemas"]["Cylinder"] | components["schemas"]["Sphere"])[];
        };
        /**
         * MeasureIn
         * @description What to measure of each run (see ``GET /api/studies/measures``).
         */
        MeasureIn: {
            /**
             * Kind
             * @enum {string}
             */
            kind: "peak" | "min" | "peak_abs" | "final" | "mean" | "max_abs_difference" | "rms_difference" | "energy_dissipated" | "energy_supplied";
            /**
             * Other
             * @description Second series of a *_difference measure.
             */
            other?: string | null;
            /**
             * Signal
             * @description Series measured, e.g. 'thetaA', 'F1', 'b3.P'.
             */
            signal?: string | null;
        };
        /** MeasureInfo */
        MeasureInfo: {
            /** Description */
            description: string;
            /**
             * Kind
             * @enum {string}
             */
            kind: "peak" | "min" | "peak_abs" | "final" | "mean" | "max_abs_difference" | "rms_difference" | "energy_dissipated" | "energy_supplied";
            /**
             * Needs
             * @description The fields of measure this kind needs.
             */
            needs: ("signal" | "other")[];
        };
        /**
         * ModelDocument
         * @description A whole model document (format ``bondstudio-model``, version 2).
         */
        ModelDocument: {
            /** Bonds */
            bonds?: components["schemas"]["Bond"][];
            /**
             * Description
             * @default
             */
            description: string;
            /** Elements */
            elements?: components["schemas"]["Element"][];
            /**
             * Format
             * @default bondstudio-model
             * @constant
             */
            format: "bondstudio-model";
            /**
             * Layout
             * @description Editor-only data (positions); never read by the engine.
             */
            layout?: {
                [key: string]: unknown;
            };
            /**
             * Modules
             * @description Submodels used by elements of type 'module'.
             */
            modules?: {
                [key: string]: components["schemas"]["Submodel"];
            };
            /** Name */
            name: string;
            /** Observers */
            observers?: components["schemas"]["Observer"][];
            /** Outputs */
            outputs?: {
                [key: string]: components["schemas"]["Output"];
            };
            /** Parameters */
            parameters?: {
                [key: string]: components["schemas"]["Parameter"];
            };
            /** Plots */
            plots?: components["schemas"]["Plot"][];
            /** @description What the 3D view shows (links, joints, pulleys, string-tubes) and which result variables move it; never read by the engine (see bondstudio.model.scene). */
            scene?: components["schemas"]["Scene"] | null;
            simulation?: components["schemas"]["Simulation"];
            /**
             * Version
             * @default 2
             * @constant
             */
            version: 2;
        };
        /**
         * Observer
         * @description A named integral, e.g. a joint angle as the integral of its junction's flow.
         */
        Observer: {
            /**
             * Description
             * @default
             */
            description: string;
            /**
             * Initial
             * @description Value at t = 0.
             * @default 0
             */
            initial: number | string;
            /**
             * Integrand
             * @description Expression to integrate over time, e.g. 'jA.f'.
             */
            integrand: string;
            /**
             * Name
             * @description A name usable in expressions: a letter or _, then letters, digits or _.
             */
            name: string;
            /**
             * Unit
             * @default
             */
            unit: string;
        };
        /**
         * Output
         * @description A named output: an expression evaluated on the result, e.g. a string tension or a power.
         */
        Output: {
            /**
             * Description
             * @default
             */
            description: string;
            /** Expression */
            expression: string;
            /**
             * Unit
             * @default
             */
            unit: string;
        };
        /**
         * Parameter
         * @description A named model parameter: what sliders and ``--set NAME=VALUE`` change.
         */
        Parameter: {
            /**
             * Description
             * @default
             */
            description: string;
            /**
             * Max
             * @description Upper end of the slider.
             */
            max?: number | null;
            /**
             * Min
             * @description Lower end of the slider.
             */
            min?: number | null;
            /**
             * Unit
             * @description SI unit, e.g. 'kg m^2', 'N/m'.
             * @default
             */
            unit: string;
            /**
             * Value
             * @description A number, or an expression of other parameters.
             */
            value: number | string;
        };
        /**
         * ParameterSpec
         * @description A parameter or law of an element type.
         */
        ParameterSpec: {
            /** Choice */
            choice?: string | null;
            /** Default */
            default?: number | string | null;
            /** Description */
            description: string;
            /**
             * Kind
             * @default value
             * @enum {string}
             */
            kind: "value" | "law";
            /** Name */
            name: string;
            /** Unit */
            unit: string;
            /**
             * Variables
             * @default []
             */
            variables: string[];
        };
        /** PlaybackRequest */
        PlaybackRequest: {
            /** Loop */
            loop?: boolean | null;
            /** Playing */
            playing?: boolean | null;
            /**
             * Speed
             * @description Simulated seconds per second of playback.
             */
            speed?: number | null;
        };
        /**
         * Plot
         * @description A plot the editor opens by default: a title and the signals it shows.
         */
        Plot: {
            /**
             * Figure
             * @description The paper figure the plot reproduces, e.g. 'Fig. 9'.
             */
            figure?: string | null;
            /** Signals */
            signals: string[];
            /** Title */
            title: string;
        };
        /**
         * Port
         * @description A port of a submodel: the inner element (and its port) that an outer bond attaches to.
         */
        Port: {
            /**
             * Dimension
             * @default 1
             */
            dimension: number;
            /**
             * Element
             * @description A name usable in expressions: a letter or _, then letters, digits or _.
             */
            element: string;
            /** Port */
            port?: string | null;
        };
        /**
         * Pose
         * @description A free body: its position and orientation in the parent's frame, as expressions.
         */
        Pose: {
            /** Position */
            position: [
                string,
                string,
                string
            ];
            /** @description Default: the parent's orientation. */
            rotation?: components["schemas"]["Rotation"] | null;
        };
        /**
         * PowerRequest
         * @description A simulation whose power transactions are wanted: the body of ``/api/simulate`` without ``series``.
         * @example {
         *       "model": {
         *         "bonds": [
         *           {
         *             "from": "F",
         *             "id": "b1",
         *             "to": "J"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b2",
         *             "to": "M"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b3",
         *             "to": "K"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b4",
         *             "to": "D"
         *           }
         *         ],
         *         "elements": [
         *           {
         *             "id": "F",
         *             "parameters": {
         *               "effort": "sin(10*t)"
         *             },
         *             "type": "Se"
         *           },
         *           {
         *             "id": "J",
         *             "type": "1"
         *           },
         *           {
         *             "id": "M",
         *             "parameters": {
         *               "inertance": "m"
         *             },
         *             "type": "I"
         *           },
         *           {
         *             "id": "K",
         *             "parameters": {
         *               "stiffness": "k"
         *             },
         *             "type": "C"
         *           },
         *           {
         *             "id": "D",
         *             "parameters": {
         *               "resistance": "b"
         *             },
         *             "type": "R"
         *           }
         *         ],
         *         "format": "bondstudio-model",
         *         "name": "Driven mass-spring-damper",
         *         "parameters": {
         *           "b": {
         *             "unit": "N s/m",
         *             "value": 2
         *           },
         *           "k": {
         *             "unit": "N/m",
         *             "value": 100
         *           },
         *           "m": {
         *             "unit": "kg",
         *             "value": 1
         *           }
         *         },
         *         "version": 1
         *       },
         *       "parameters": {
         *         "k": 400
         *       },
         *       "points": 201,
         *       "t_end": 2
         *     }
         */
        PowerRequest: {
            /** Atol */
            atol?: number | null;
            /** Max Step */
            max_step?: number | null;
            /**
             * Method
             * @description Integrator, e.g. LSODA, BDF, Radau, RK45.
             */
            method?: string | null;
            /**
             * Model
             * @description A model document (format bondstudio-model); older versions are migrated.
             */
            model: components["schemas"]["ModelDocument"];
            /**
             * Parameters
             * @description Model parameters to override, by name: {"alpha": 0.2}.
             */
            parameters?: {
                [key: string]: number;
            };
            /**
             * Points
             * @description Output points, evenly spaced from 0 to t_end.
             */
            points?: number | null;
            /** Rtol */
            rtol?: number | null;
            /**
             * T End
             * @description End time in seconds (default: the model's).
             */
            t_end?: number | null;
        };
        /**
         * PowerResponse
         * @description The power transactions of a run (Fig. 11 of the paper, for any model).
         */
        PowerResponse: {
            /**
             * Elements
             * @description Each source's, two-port's, storage's and resistor's power over time, in the sense of its role.
             */
            elements: {
                [key: string]: (number | null)[];
            };
            /**
             * Series
             * @description Power by role over time, in W: input, external, stored, dissipated and the residual input + external - stored - dissipated.
             */
            series: {
                [key: string]: (number | null)[];
            };
            /**
             * Stats
             * @description method, nfev, seconds, points, t_end.
             */
            stats: {
                [key: string]: unknown;
            };
            /** T */
            t: number[];
            /** Table */
            table: components["schemas"]["PowerRow"][];
            totals: components["schemas"]["PowerTotals"];
        };
        /**
         * PowerRow
         * @description One element's part in the energy balance over the run.
         */
        PowerRow: {
            /** Element */
            element: string;
            /**
             * Energy
             * @description Energy through the element over the run, in J, in the sense of its role (for a storage element: its change of energy).
             */
            energy: number | null;
            /**
             * Energy End
             * @description Storage only: stored energy at t_end, in J.
             */
            energy_end?: number | null;
            /**
             * Energy Start
             * @description Storage only: stored energy at t = 0, in J.
             */
            energy_start?: number | null;
            /**
             * Peak Power
             * @description Largest magnitude of its power, in W.
             */
            peak_power: number | null;
            /**
             * Role
             * @description input (sources), external (what a non-conservative two-port draws from outside), stored (storage elements), dissipated (resistors).
             * @enum {string}
             */
            role: "input" | "external" | "stored" | "dissipated";
        } & {
            [key: string]: unknown;
        };
        /**
         * PowerTotals
         * @description Energies of the whole run, in J, and how well they balance.
         */
        PowerTotals: {
            /**
             * Balance Error
             * @description supplied - stored - dissipated.
             */
            balance_error: number | null;
            /** Dissipated */
            dissipated: number | null;
            /** External */
            external: number | null;
            /** Input */
            input: number | null;
            /**
             * Relative Error
             * @description |balance_error| over the input (or supplied) energy.
             */
            relative_error: number | null;
            /** Stored */
            stored: number | null;
            /**
             * Supplied
             * @description input + external.
             */
            supplied: number | null;
        } & {
            [key: string]: unknown;
        };
        /**
         * Problem
         * @description One thing wrong with a request: what, where, and what to do about it.
         */
        Problem: {
            /**
             * Bonds
             * @description Ids of the bonds at fault.
             */
            bonds?: string[];
            /**
             * Code
             * @description Stable machine-readable code, e.g. 'invalid-field', 'causal-conflict'.
             */
            code: string;
            /**
             * Elements
             * @description Ids of the elements at fault.
             */
            elements?: string[];
            /**
             * Field
             * @description Request field at fault, e.g. 'model.bonds[3].to'.
             */
            field?: string | null;
            /**
             * Hint
             * @description What to do about it.
             */
            hint?: string | null;
            /**
             * Message
             * @description One sentence for people.
             */
            message: string;
            /**
             * Severity
             * @default error
             */
            severity: string;
        };
        /**
         * Pulley
         * @description A pulley fixed to a link (it turns with it), centred on ``center`` with its ``axis``.
         */
        Pulley: {
            /**
             * Axis
             * @description Axis of the pulley in its link's frame (usually the joint axis).
             */
            axis: [
                number,
                number,
                number
            ];
            /**
             * Center
             * @default [
             *       0,
             *       0,
             *       0
             *     ]
             */
            center: [
                number,
                number,
                number
            ];
            /**
             * Color
             * @description '#rrggbb'
             * @default #8a95a5
             */
            color: string;
            /** Id */
            id: string;
            /** Label */
            label?: string | null;
            /**
             * Link
             * @description Link it is fixed to; null: the ground.
             */
            link?: string | null;
            /**
             * Radius
             * @description Radius in m, a number or a parameter expression such as 'r1A'.
             */
            radius: number | string;
            /**
             * Width
             * @default 0.003
             */
            width: number;
        };
        /**
         * ResultIn
         * @description A result the editor already has: times and the series the scene reads (or all of them).
         */
        ResultIn: {
            /** Series */
            series: {
                [key: string]: (number | null)[];
            };
            /** T */
            t: number[];
        };
        /**
         * RevisionInfo
         * @description One revision of a saved model, without its document.
         */
        RevisionInfo: {
            /** Created At */
            created_at: string;
            /** Message */
            message: string;
            /** Number */
            number: number;
            /** Sha256 */
            sha256: string;
            /**
             * Size
             * @description Bytes of the stored document.
             */
            size: number;
        };
        /**
         * Rotation
         * @description A rotation matrix by its columns (the body axes in the parent's frame), as expressions.
         */
        Rotation: {
            /** U1 */
            u1: [
                string,
                string,
                string
            ];
            /** U2 */
            u2: [
                string,
                string,
                string
            ];
            /**
             * U3
             * @description Default: u1 x u2.
             */
            u3?: [
                string,
                string,
                string
            ] | null;
        };
        /**
         * SavedModelInfo
         * @description A saved model, as listed.
         */
        SavedModelInfo: {
            /** Created At */
            created_at: string;
            /**
             * Deleted At
             * @description When it went to the trash (then it can be restored).
             */
            deleted_at?: string | null;
            /** Id */
            id: string;
            /** Name */
            name: string;
            /**
             * Revision
             * @description Number of the latest revision (the first is 1).
             */
            revision: number;
            /** Updated At */
            updated_at: string;
        };
        /**
         * SavedModelOut
         * @description A saved model with one revision's document.
         */
        SavedModelOut: {
            /** Created At */
            created_at: string;
            /**
             * Deleted At
             * @description When it went to the trash (then it can be restored).
             */
            deleted_at?: string | null;
            document: components["schemas"]["ModelDocument"];
            /** Id */
            id: string;
            /**
             * Message
             * @default
             */
            message: string;
            /** Name */
            name: string;
            /**
             * Opened Revision
             * @description The revision whose document this is.
             */
            opened_revision: number;
            /**
             * Revision
             * @description Number of the latest revision (the first is 1).
             */
            revision: number;
            /** Updated At */
            updated_at: string;
        };
        /**
         * SaveModel
         * @description Save a new revision of a model. Earlier revisions are kept.
         */
        SaveModel: {
            /**
             * Base Revision
             * @description The revision this edit started from; refused (409) if someone saved since.
             */
            base_revision?: number | null;
            /**
             * Message
             * @default
             */
            message: string;
            /**
             * Model
             * @description A model document (format bondstudio-model); older versions are migrated.
             */
            model: components["schemas"]["ModelDocument"];
            /**
             * Name
             * @description Rename the model.
             */
            name?: string | null;
        };
        /**
         * Scene
         * @description What the 3D view of a model shows: links, pulleys and string-tubes, and what moves them.
         */
        Scene: {
            camera?: components["schemas"]["Camera"] | null;
            /** Links */
            links?: components["schemas"]["Link"][];
            /** Pulleys */
            pulleys?: components["schemas"]["Pulley"][];
            /** Strings */
            strings?: components["schemas"]["StringTube"][];
            /**
             * Tension Max
             * @description Tension (N) drawn fully red; default: the largest tension of the result.
             */
            tension_max?: number | string | null;
        };
        /**
         * ShowRequest
         * @description What a session shows: a model (with a ``scene``) and its result, given or to be simulated.
         */
        ShowRequest: {
            /**
             * Model
             * @description A model document with a `scene` section.
             */
            model: {
                [key: string]: unknown;
            };
            /**
             * Parameters
             * @description Parameter overrides (sliders).
             */
            parameters?: {
                [key: string]: number;
            };
            /** Points */
            points?: number | null;
            /** @description The result to show; omitted: simulate here. */
            result?: components["schemas"]["ResultIn"] | null;
            /** T End */
            t_end?: number | null;
        };
        /**
         * SimulateRequest
         * @description A simulation: the model, parameter overrides, time span and solver options.
         * @example {
         *       "model": {
         *         "bonds": [
         *           {
         *             "from": "F",
         *             "id": "b1",
         *             "to": "J"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b2",
         *             "to": "M"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b3",
         *             "to": "K"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b4",
         *             "to": "D"
         *           }
         *         ],
         *         "elements": [
         *           {
         *             "id": "F",
         *             "parameters": {
         *               "effort": "sin(10*t)"
         *             },
         *             "type": "Se"
         *           },
         *           {
         *             "id": "J",
         *             "type": "1"
         *           },
         *           {
         *             "id": "M",
         *             "parameters": {
         *               "inertance": "m"
         *             },
         *             "type": "I"
         *           },
         *           {
         *             "id": "K",
         *             "parameters": {
         *               "stiffness": "k"
         *             },
         *             "type": "C"
         *           },
         *           {
         *             "id": "D",
         *             "parameters": {
         *               "resistance": "b"
         *             },
         *             "type": "R"
         *           }
         *         ],
         *         "format": "bondstudio-model",
         *         "name": "Driven mass-spring-damper",
         *         "parameters": {
         *           "b": {
         *             "unit": "N s/m",
         *             "value": 2
         *           },
         *           "k": {
         *             "unit": "N/m",
         *             "value": 100
         *           },
         *           "m": {
         *             "unit": "kg",
         *             "value": 1
         *           }
         *         },
         *         "version": 1
         *       },
         *       "parameters": {
         *         "k": 400
         *       },
         *       "points": 201,
         *       "t_end": 2
         *     }
         */
        SimulateRequest: {
            /** Atol */
            atol?: number | null;
            /** Max Step */
            max_step?: number | null;
            /**
             * Method
             * @description Integrator, e.g. LSODA, BDF, Radau, RK45.
             */
            method?: string | null;
            /**
             * Model
             * @description A model document (format bondstudio-model); older versions are migrated.
             */
            model: components["schemas"]["ModelDocument"];
            /**
             * Parameters
             * @description Model parameters to override, by name: {"Ks1": 2000}.
             */
            parameters?: {
                [key: string]: number;
            };
            /**
             * Points
             * @description Output points, evenly spaced from 0 to t_end.
             */
            points?: number | null;
            /** Rtol */
            rtol?: number | null;
            /**
             * Series
             * @description Answer only these series (default: all), e.g. ["thetaA", "b3.e"].
             */
            series?: string[] | null;
            /**
             * T End
             * @description End time in seconds (default: the model's).
             */
            t_end?: number | null;
        };
        /**
         * SimulateResponse
         * @description Time series by name: states, observers, outputs, each bond's e, f and P, storage energies.
         */
        SimulateResponse: {
            /**
             * Columns
             * @description The CSV column order (after t).
             */
            columns: string[];
            /**
             * Series
             * @description Series by name (the CLI's CSV columns, plus each bond's P and storage E); null where not finite.
             */
            series: {
                [key: string]: (number | null)[];
            };
            /**
             * Stats
             * @description method, nfev, seconds, points, t_end.
             */
            stats: {
                [key: string]: unknown;
            };
            /** T */
            t: number[];
        };
        /**
         * Simulation
         * @description Default simulation settings of the model (each can be overridden per run).
         */
        Simulation: {
            /**
             * Atol
             * @default 1e-10
             */
            atol: number;
            /** Max Step */
            max_step?: number | null;
            /**
             * Method
             * @default LSODA
             */
            method: string;
            /**
             * Points
             * @default 501
             */
            points: number;
            /**
             * Rtol
             * @default 1e-8
             */
            rtol: number;
            /**
             * T End
             * @default 1
             */
            t_end: number;
        };
        /**
         * Sphere
         * @description A sphere (a knuckle, a fingertip) centred at ``center`` of its link's frame.
         */
        Sphere: {
            /**
             * Center
             * @default [
             *       0,
             *       0,
             *       0
             *     ]
             */
            center: [
                number,
                number,
                number
            ];
            /**
             * Color
             * @description '#rrggbb'
             * @default #e0bfa0
             */
            color: string;
            /**
             * @description discriminator enum property added by openapi-typescript
             * @enum {string}
             */
            kind: "sphere";
            /** Opacity */
            opacity?: number | null;
            /** Radius */
            radius: number;
        };
        /** StateInfo */
        StateInfo: {
            /** Element */
            element?: string | null;
            /**
             * Kind
             * @description 'p' (momentum of an I), 'q' (displacement of a C) or 'observer'.
             */
            kind: string;
            /**
             * Name
             * @description Series name of the state, e.g. 'JA.p', or an observer's name.
             */
            name: string;
        } & {
            [key: string]: unknown;
        };
        /** StepBond */
        StepBond: {
            /** Bond */
            bond: string;
            /**
             * Stroke
             * @description The end of the bond that bears the causal stroke.
             * @enum {string}
             */
            stroke: "from" | "to";
            /**
             * Via
             * @description The element that propagated this stroke.
             */
            via?: string | null;
        } & {
            [key: string]: unknown;
        };
        /**
         * StringEnd
         * @description Where a string is fastened on a pulley, and which way it is wound there.
         *
         *     ``attach`` is the angle (rad) of the fastening point on the rim, measured in the pulley's
         *     plane about its axis from the pulley's reference direction (the part of the link's x axis,
         *     else z axis, normal to the pulley axis). From the point where the string leaves the rim
         *     towards the tube, it is wound about the axis in the sense ``wind`` (+1 right-handed, -1
         *     left-handed) up to the fastening point.
         */
        StringEnd: {
            /**
             * Attach
             * @default 0
             */
            attach: number;
            /** Pulley */
            pulley: string;
            /**
             * Wind
             * @default 1
             * @enum {integer}
             */
            wind: 1 | -1;
        };
        /**
         * StringTube
         * @description A string in its tube, from the ``start`` pulley along ``route`` to the ``end`` pulley.
         */
        StringTube: {
            end: components["schemas"]["StringEnd"];
            /** Id */
            id: string;
            /** Label */
            label?: string | null;
            /**
             * Route
             * @description The tube's centre line in the ground frame, from the end nearer the start pulley to the end nearer the end pulley; the string runs straight from each tube end to its pulley.
             */
            route: [
                number,
                number,
                number
            ][];
            /**
             * Slack Below
             * @description Tension (N) at or below which the string is slack.
             * @default 0.000001
             */
            slack_below: number;
            start: components["schemas"]["StringEnd"];
            /**
             * Tension
             * @description Tension in N, e.g. 'F1'; at or below slack_below the string is slack.
             */
            tension: string;
            /**
             * Tube Color
             * @description '#rrggbb'
             * @default #5a6270
             */
            tube_color: string;
            /**
             * Tube Radius
             * @default 0.0015
             */
            tube_radius: number;
        };
        /** StudyAxisOut */
        StudyAxisOut: {
            /** Parameter */
            parameter: string;
            /** Values */
            values: number[];
        };
        /**
         * StudyFailure
         * @description A run of the grid that failed (its value is null).
         */
        StudyFailure: {
            /** Diagnostics */
            diagnostics: {
                [key: string]: unknown;
            }[];
            /** Parameters */
            parameters: {
                [key: string]: number;
            };
        } & {
            [key: string]: unknown;
        };
        /** StudyMeasureOut */
        StudyMeasureOut: {
            /** Kind */
            kind: string;
            /** Other */
            other?: string | null;
            /** Signal */
            signal?: string | null;
        };
        /**
         * StudyRequest
         * @description A parameter study: the model over a grid of one or two parameters, one measure per run.
         * @example {
         *       "axes": [
         *         {
         *           "parameter": "k",
         *           "values": [
         *             100,
         *             400
         *           ]
         *         },
         *         {
         *           "count": 2,
         *           "parameter": "b",
         *           "start": 1,
         *           "stop": 4
         *         }
         *       ],
         *       "measure": {
         *         "kind": "peak_abs",
         *         "signal": "K.q"
         *       },
         *       "model": {
         *         "bonds": [
         *           {
         *             "from": "F",
         *             "id": "b1",
         *             "to": "J"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b2",
         *             "to": "M"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b3",
         *             "to": "K"
         *           },
         *           {
         *             "from": "J",
         *             "id": "b4",
         *             "to": "D"
         *           }
         *         ],
         *         "elements": [
         *           {
         *             "id": "F",
         *             "parameters": {
         *               "effort": "sin(10*t)"
         *             },
         *             "type": "Se"
         *           },
         *           {
         *             "id": "J",
         *             "type": "1"
         *           },
         *           {
         *             "id": "M",
         *             "parameters": {
         *               "inertance": "m"
         *             },
         *             "type": "I"
         *           },
         *           {
         *             "id": "K",
         *             "parameters": {
         *               "stiffness": "k"
         *             },
         *             "type": "C"
         *           },
         *           {
         *             "id": "D",
         *             "parameters": {
         *               "resistance": "b"
         *             },
         *             "type": "R"
         *           }
         *         ],
         *         "format": "bondstudio-model",
         *         "name": "Driven mass-spring-damper",
         *         "parameters": {
         *           "b": {
         *             "unit": "N s/m",
         *             "value": 2
         *           },
         *           "k": {
         *             "unit": "N/m",
         *             "value": 100
         *           },
         *           "m": {
         *             "unit": "kg",
         *             "value": 1
         *           }
         *         },
         *         "version": 1
         *       },
         *       "settings": {
         *         "points": 51,
         *         "t_end": 1
         *       }
         *     }
         */
        StudyRequest: {
            /**
             * Axes
             * @description One axis (a line) or two (a heat map).
             */
            axes: components["schemas"]["AxisIn"][];
            measure: components["schemas"]["MeasureIn"];
            /**
             * Model
             * @description A model document (format bondstudio-model); older versions are migrated.
             */
            model: components["schemas"]["ModelDocument"];
            /**
             * Parameters
             * @description Other parameters to override in every run, by name.
             */
            parameters?: {
                [key: string]: number;
            };
            settings?: components["schemas"]["StudySettingsIn"];
        };
        /**
         * StudyResultOut
         * @description The values of a study on its grid.
         */
        StudyResultOut: {
            /** Axes */
            axes: components["schemas"]["StudyAxisOut"][];
            /** Failures */
            failures: components["schemas"]["StudyFailure"][];
            measure: components["schemas"]["StudyMeasureOut"];
            /** Shape */
            shape: number[];
            /**
             * Values
             * @description Row-major: values[i * len(axes[1].values) + j] is the run at axes[0].values[i], axes[1].values[j]; null where the run failed or was cancelled.
             */
            values: (number | null)[];
        };
        /**
         * StudySettingsIn
         * @description Simulation settings of every run (default: the model's own).
         */
        StudySettingsIn: {
            /** Atol */
            atol?: number | null;
            /** Max Step */
            max_step?: number | null;
            /** Method */
            method?: string | null;
            /** Points */
            points?: number | null;
            /** Rtol */
            rtol?: number | null;
            /** T End */
            t_end?: number | null;
        };
        /**
         * StudyStatus
         * @description A study and how far it has come; ``result`` once it is done (or cancelled, with what ran).
         */
        StudyStatus: {
            /** Created At */
            created_at: string;
            /**
             * Detail
             * @description Why a failed study failed.
             */
            detail?: components["schemas"]["Problem"][] | null;
            /**
             * Done
             * @description Runs finished (successfully or not).
             */
            done: number;
            /** Finished At */
            finished_at?: string | null;
            /** Id */
            id: string;
            /**
             * Progress
             * @description WebSocket address of the progress stream.
             */
            progress: string;
            result?: components["schemas"]["StudyResultOut"] | null;
            /**
             * Seconds
             * @description Wall-clock seconds from start to finish (or so far).
             */
            seconds?: number | null;
            /** Started At */
            started_at?: string | null;
            /**
             * Status
             * @enum {string}
             */
            status: "queued" | "running" | "done" | "failed" | "cancelled";
            /**
             * Total
             * @description Runs of the grid.
             */
            total: number;
        };
        /**
         * Submodel
         * @description A bond graph in its own right, used by reference (element type 'module') with its own
         *     parameters; its names are prefixed with the instance id (``link1__m``) when it is used.
         */
        Submodel: {
            /** Bonds */
            bonds?: components["schemas"]["Bond"][];
            /**
             * Description
             * @default
             */
            description: string;
            /** Elements */
            elements?: components["schemas"]["Element"][];
            /** Observers */
            observers?: components["schemas"]["Observer"][];
            /** Outputs */
            outputs?: {
                [key: string]: components["schemas"]["Output"];
            };
            /** Parameters */
            parameters?: {
                [key: string]: components["schemas"]["Parameter"];
            };
            /** Ports */
            ports?: {
                [key: string]: components["schemas"]["Port"];
            };
        };
        /** TimeRequest */
        TimeRequest: {
            /**
             * Playing
             * @description Play on from there (default: pause).
             * @default false
             */
            playing: boolean | null;
            /**
             * Time
             * @description Simulated time (s) to show; clamped to the result's span.
             */
            time: number;
        };
        /** ViewerState */
        ViewerState: {
            /**
             * Clients
             * @description Browsers showing this session.
             * @default 0
             */
            clients: number;
            /** Frames */
            frames: number;
            /** Loop */
            loop: boolean;
            /** Name */
            name: string;
            /** Playing */
            playing: boolean;
            /**
             * Revision
             * @description Bumped by every new result.
             */
            revision: number;
            /**
             * Series
             * @description Series the scene reads.
             */
            series?: string[];
            /** Session */
            session: string;
            /** Speed */
            speed: number;
            /** T End */
            t_end: number;
            /** Time */
            time: number;
            /**
             * Version
             * @description Bumped by every change of time or playback.
             */
            version: number;
        };
    };
    responses: never;
    parameters: never;
    requestBodies: never;
    headers: never;
    pathItems: never;
}
export type $defs = Record<string, never>;
export interface operations {
    analyze_model_api_analyze_post: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["AnalyzeRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["AnalyzeResponse"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_elements_api_elements_get: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ElementType"][];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    health_api_health_get: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["Health"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_library_api_library_get: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["LibraryEntry"][];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    open_library_model_api_library__name__get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                name: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ModelDocument"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_models_api_models_get: {
        parameters: {
            query?: {
                /** @description List the trash instead. */
                deleted?: boolean;
            };
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelInfo"][];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    create_model_api_models_post: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["CreateModel"];
            };
        };
        responses: {
            /** @description Successful Response */
            201: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelOut"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    open_model_api_models__model_id__get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                model_id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelOut"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    save_model_api_models__model_id__put: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                model_id: string;
            };
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["SaveModel"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelOut"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    delete_model_api_models__model_id__delete: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                model_id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelInfo"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    restore_model_api_models__model_id__restore_post: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                model_id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelInfo"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_revisions_api_models__model_id__revisions_get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                model_id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["RevisionInfo"][];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    open_revision_api_models__model_id__revisions__number__get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                model_id: string;
                number: number;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SavedModelOut"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Conflict */
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    power_api_power_post: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["PowerRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["PowerResponse"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Every simulation slot is busy */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    simulate_model_api_simulate_post: {
        parameters: {
            query?: {
                /** @description csv: the CLI's CSV (t, then the columns). */
                format?: "json" | "csv";
            };
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["SimulateRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SimulateResponse"];
                    "text/csv": string;
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Every simulation slot is busy */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    start_study_api_studies_post: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["StudyRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            202: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["StudyStatus"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description As many studies as the server takes are running or waiting */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    get_study_api_studies__study_id__get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The id POST /api/studies answered. */
                study_id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["StudyStatus"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    cancel_study_api_studies__study_id__delete: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The id POST /api/studies answered. */
                study_id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["StudyStatus"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_measures_api_studies_measures_get: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["MeasureInfo"][];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    get_state_api_viewer__session__get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The editor tab's session id. */
                session: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ViewerState"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The 3D view is off */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    state_events_api_viewer__session__events_get: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The editor tab's session id. */
                session: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "text/event-stream": string;
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The 3D view is off */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    export_api_viewer__session__export_get: {
        parameters: {
            query?: {
                /** @description viser: a .viser recording; html: a page that plays it with no server. */
                format?: "viser" | "html";
                /** @description Default: the session's speed. */
                speed?: number | null;
            };
            header?: never;
            path: {
                /** @description The editor tab's session id. */
                session: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": unknown;
                    "application/octet-stream": unknown;
                    "text/html": unknown;
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The 3D view is off */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    set_playback_api_viewer__session__playback_post: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The editor tab's session id. */
                session: string;
            };
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["PlaybackRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ViewerState"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The 3D view is off */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    show_result_api_viewer__session__result_post: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The editor tab's session id. */
                session: string;
            };
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["ShowRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ViewerState"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The 3D view is off */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    set_time_api_viewer__session__time_post: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description The editor tab's session id. */
                session: string;
            };
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["TimeRequest"];
            };
        };
        responses: {
            /** @description Successful Response */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ViewerState"];
                };
            };
            /** @description Bad request */
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Not found */
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description Request too large */
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The request or its model is invalid; each problem names the field or element at fault */
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description The 3D view is off */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
}
