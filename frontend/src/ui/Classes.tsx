import { memo, useCallback, useEffect, useState, type FormEvent } from "react";
import { classesApi, type AssignmentKind, type Me } from "../api/classes";
import type { EngineSync } from "../api/sync";
import type { Assignment, SchoolClass } from "../api/wire";
import { setOpenedAssignment } from "../core/assignment";
import { readDocument } from "../core/convert";
import { setExercise } from "../core/exercise";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { Dashboard } from "./Dashboard";
import { Dialog } from "./Dialog";
import { FollowButton, GoLiveButton } from "./Follow";
import "./classes.css";

/**
 * Classes. A teacher creates a class, reads out its join code (a new one stops the old), assigns
 * the open saved model to it as a model (students open it read-only, and may take a copy) or as an
 * exercise (the exercise mode: each Check is a submission, graded on the server), and opens the
 * live dashboard. A student joins with a code (not signed in: making a student account), lists
 * the assignments of their classes and opens one. Every name and title is shown as text.
 */
export const ClassesButton = memo(function ClassesButton({ store, sync }: { store: EditorStore; sync: EngineSync }) {
  const [open, setOpen] = useState(false);
  const [board, setBoard] = useState<SchoolClass | null>(null);
  return (
    <>
      <button type="button" data-testid="classes" title="Classes: join codes, assignments, the dashboard" onClick={() => setOpen(true)}>
        Classes
      </button>
      {open && (
        <ClassesDialog
          store={store}
          sync={sync}
          onClose={() => setOpen(false)}
          onDashboard={(c) => {
            setOpen(false);
            setBoard(c);
          }}
        />
      )}
      {board && <Dashboard classId={board.id} name={board.name} onClose={() => setBoard(null)} />}
    </>
  );
});

function errorText(e: unknown): string {
  return (e as Error).message;
}

export function ClassesDialog({
  store,
  sync,
  onClose,
  onDashboard,
}: {
  store: EditorStore;
  sync: EngineSync;
  onClose: () => void;
  onDashboard: (c: SchoolClass) => void;
}) {
  const [me, setMe] = useState<Me | null>(null);
  const [classes, setClasses] = useState<SchoolClass[] | null>(null);
  const [assignments, setAssignments] = useState<Map<string, Assignment[]>>(new Map());
  const [error, setError] = useState<string | null>(null);

  const reload = useCallback(async () => {
    try {
      const who = await classesApi.me().catch((): Me => ({ auth: false, user: null }));
      setMe(who);
      if (who.auth && !who.user) {
        setClasses([]);
        return;
      }
      const list = await classesApi.list();
      setClasses(list);
      const pairs = await Promise.all(list.map(async (c) => [c.id, await classesApi.assignments(c.id)] as const));
      setAssignments(new Map(pairs));
    } catch (e) {
      setError(errorText(e));
    }
  }, []);
  useEffect(() => {
    void reload();
  }, [reload]);

  const teaches = me !== null && (!me.auth || me.user?.role === "teacher" || me.user?.role === "admin");
  const signedOut = me !== null && me.auth && !me.user;

  const openAssignment = async (a: Assignment) => {
    try {
      const opened = await classesApi.open(a.id);
      let doc = readDocument(opened.document);
      if (a.kind === "exercise") doc = setExercise(doc, true);
      store.load(doc, { readOnly: true });
      setOpenedAssignment(store, { id: a.id, classId: a.class_id, kind: a.kind, title: a.title });
      if (a.kind === "model") sync.runWhenAnalysed();
      store.notify(a.kind === "exercise" ? `Exercise ${a.title}: place the causal strokes, then Check` : `Opened ${a.title} (read-only: Make a copy to edit it)`);
      onClose();
    } catch (e) {
      setError(errorText(e));
    }
  };

  return (
    <Dialog label="Classes" title="Classes" className="bs-classes" testId="classes-dialog" onClose={onClose}>
      {error && (
        <p className="bs-error" data-testid="classes-error">
          {error}
        </p>
      )}
      {me === null && <p className="bs-muted">Loading…</p>}
      {me !== null && !teaches && (
        <JoinClassForm
          signedOut={signedOut}
          onJoined={(c) => {
            setError(null);
            store.notify(`You joined ${c.name}`);
            void reload();
          }}
          onError={setError}
        />
      )}
      {teaches && <NewClassForm onCreated={() => void reload()} onError={setError} />}
      {classes !== null && classes.length === 0 && !signedOut && (
        <p className="bs-muted" data-testid="no-classes">
          {teaches ? "No class yet: create one, then give its students the join code." : "You are in no class yet: type the code your teacher gave."}
        </p>
      )}
      <ul className="bs-class-list">
        {(classes ?? []).map((c) => (
          <ClassCard
            key={c.id}
            store={store}
            klass={c}
            assignments={assignments.get(c.id) ?? []}
            onChanged={() => void reload()}
            onError={setError}
            onOpen={(a) => void openAssignment(a)}
            onDashboard={() => onDashboard(c)}
          />
        ))}
      </ul>
    </Dialog>
  );
}

/**
 * Join a class with its code; `signedOut`: also the e-mail, name and password of the new student
 * account it makes (the answer signs it in). Exported for the sign-in page, where a student who
 * has no account yet starts.
 */
export function JoinClassForm({ signedOut, onJoined, onError }: { signedOut: boolean; onJoined: (c: SchoolClass) => void; onError: (e: string) => void }) {
  const [code, setCode] = useState("");
  const [email, setEmail] = useState("");
  const [name, setName] = useState("");
  const [password, setPassword] = useState("");
  const [busy, setBusy] = useState(false);
  const submit = async (e: FormEvent) => {
    e.preventDefault();
    setBusy(true);
    try {
      const c = await classesApi.join(code, signedOut ? { email, name, password } : undefined);
      setCode("");
      onJoined(c);
    } catch (err) {
      onError(errorText(err));
    } finally {
      setBusy(false);
    }
  };
  return (
    <form className="bs-class-form" data-testid="join-form" onSubmit={(e) => void submit(e)}>
      <h3>Join a class</h3>
      <label>
        Join code{" "}
        <input data-testid="join-code-input" value={code} maxLength={32} autoComplete="off" spellCheck={false} placeholder="ABCD2345" onChange={(e) => setCode(e.target.value)} />
      </label>
      {signedOut && (
        <>
          <p className="bs-muted">New here? These make your student account.</p>
          <label>
            E-mail <input data-testid="join-email" type="email" value={email} maxLength={254} autoComplete="email" onChange={(e) => setEmail(e.target.value)} />
          </label>
          <label>
            Name <input data-testid="join-name" value={name} maxLength={200} autoComplete="name" onChange={(e) => setName(e.target.value)} />
          </label>
          <label>
            Password <input data-testid="join-password" type="password" value={password} maxLength={1024} autoComplete="new-password" onChange={(e) => setPassword(e.target.value)} />
          </label>
        </>
      )}
      <button type="submit" className="bs-primary" data-testid="join-submit" disabled={busy || code.trim() === ""}>
        Join
      </button>
    </form>
  );
}

function NewClassForm({ onCreated, onError }: { onCreated: (c: SchoolClass) => void; onError: (e: string) => void }) {
  const [name, setName] = useState("");
  const [busy, setBusy] = useState(false);
  const submit = async (e: FormEvent) => {
    e.preventDefault();
    setBusy(true);
    try {
      const c = await classesApi.create(name);
      setName("");
      onCreated(c);
    } catch (err) {
      onError(errorText(err));
    } finally {
      setBusy(false);
    }
  };
  return (
    <form className="bs-class-form" data-testid="new-class-form" onSubmit={(e) => void submit(e)}>
      <label>
        New class <input data-testid="new-class-name" value={name} maxLength={200} placeholder="Dynamics, group B" onChange={(e) => setName(e.target.value)} />
      </label>
      <button type="submit" className="bs-primary" data-testid="new-class-create" disabled={busy || name.trim() === ""}>
        Create
      </button>
    </form>
  );
}

function ClassCard({
  store,
  klass,
  assignments,
  onChanged,
  onError,
  onOpen,
  onDashboard,
}: {
  store: EditorStore;
  klass: SchoolClass;
  assignments: Assignment[];
  onChanged: () => void;
  onError: (e: string) => void;
  onOpen: (a: Assignment) => void;
  onDashboard: () => void;
}) {
  const teacher = klass.role === "teacher";
  return (
    <li className="bs-class" data-testid="class" data-class-id={klass.id}>
      <div className="bs-class-head">
        <b className="bs-class-name" data-testid="class-name">
          {klass.name}
        </b>
        {teacher && (
          <span className="bs-class-code">
            join code{" "}
            <code data-testid="join-code" title="Students type this to join (case and dashes do not matter)">
              {klass.join_code}
            </code>
            <button
              type="button"
              data-testid="renew-code"
              title="A new code: the old one stops working at once"
              onClick={() => classesApi.renewCode(klass.id).then(onChanged, (e: unknown) => onError(errorText(e)))}
            >
              New code
            </button>
          </span>
        )}
        {teacher && (
          <span className="bs-muted" data-testid="class-members">
            {klass.members === 1 ? "1 student" : `${klass.members} students`}
          </span>
        )}
        {teacher && (
          <button type="button" className="bs-primary" data-testid="open-dashboard" onClick={onDashboard}>
            Dashboard
          </button>
        )}
        {/* following the teacher live (ui/Follow.tsx) */}
        {teacher ? <GoLiveButton classId={klass.id} className={klass.name} /> : <FollowButton classId={klass.id} className={klass.name} />}
      </div>
      {assignments.length > 0 ? (
        <ul className="bs-assignments">
          {assignments.map((a) => (
            <li key={a.id} data-testid="assignment" data-kind={a.kind}>
              <span className={`bs-kind ${a.kind}`}>{a.kind === "exercise" ? "exercise" : "model"}</span>
              <span className="bs-assignment-title">{a.title}</span>
              <span className="bs-muted">rev. {a.revision}</span>
              <button type="button" data-testid="open-assignment" onClick={() => onOpen(a)}>
                Open
              </button>
            </li>
          ))}
        </ul>
      ) : (
        <p className="bs-muted">Nothing assigned yet.</p>
      )}
      {teacher && <AssignForm store={store} klass={klass} onAssigned={onChanged} onError={onError} />}
    </li>
  );
}

function AssignForm({ store, klass, onAssigned, onError }: { store: EditorStore; klass: SchoolClass; onAssigned: () => void; onError: (e: string) => void }) {
  const { saved, name, readOnly } = useEditorSelector(store, (s) => ({ saved: s.saved, name: s.doc.name, readOnly: !!s.readOnly }));
  const dirty = store.dirty;
  const [title, setTitle] = useState(name);
  const [kind, setKind] = useState<AssignmentKind>("exercise");
  const [busy, setBusy] = useState(false);
  const why = readOnly ? "a read-only model is not yours to assign: make a copy and save it" : !saved ? "save the model first" : dirty ? "save your changes first (the saved revision is what students get)" : null;
  const submit = async (e: FormEvent) => {
    e.preventDefault();
    if (!saved) return;
    setBusy(true);
    try {
      await classesApi.assign(klass.id, { model_id: saved.id, revision: saved.opened ?? saved.revision, kind, title: title.trim() || name });
      store.notify(`Assigned ${title.trim() || name} to ${klass.name}`);
      onAssigned();
    } catch (err) {
      onError(errorText(err));
    } finally {
      setBusy(false);
    }
  };
  return (
    <form className="bs-class-form bs-assign" data-testid="assign-form" onSubmit={(e) => void submit(e)}>
      <label>
        Assign the open model as{" "}
        <select data-testid="assign-kind" value={kind} onChange={(e) => setKind(e.target.value as AssignmentKind)}>
          <option value="exercise">an exercise (students place the strokes)</option>
          <option value="model">a model to look at</option>
        </select>
      </label>
      <label>
        titled <input data-testid="assign-title" value={title} maxLength={200} onChange={(e) => setTitle(e.target.value)} />
      </label>
      <button type="submit" data-testid="assign-submit" disabled={busy || why !== null} title={why ?? `Assign revision ${saved?.revision ?? ""} of ${name}`}>
        Assign
      </button>
      {why && <span className="bs-muted">({why})</span>}
    </form>
  );
}
