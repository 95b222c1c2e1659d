import type { EditorStore } from "../core/store";
import { Dialog } from "./Dialog";
import { downloadDocument } from "./Documents";
import { useAccount } from "./SignIn";

/**
 * "Take a copy" of a share link's model by someone not signed in: a copy is a model of one's own
 * on the server, so it needs an account. Sign in (the link opens again, signed in, and Take a
 * copy saves it), or Download keeps the model as a file on this computer (Upload opens it).
 */
export function SignInToCopy({ store, onClose }: { store: EditorStore; onClose: () => void }) {
  const account = useAccount();
  return (
    <Dialog label="Take a copy" title="Take a copy" className="bs-share" testId="copy-needs-sign-in" onClose={onClose}>
      <p>A copy is a model of your own, saved on this server: sign in first, then Take a copy. Looking at the model, running it and moving its sliders need no account.</p>
      <p className="bs-muted">Without an account, Download keeps this model as a file on this computer; Upload opens it again in any BondStudio editor.</p>
      <div className="bs-share-actions">
        <button
          type="button"
          className="bs-primary"
          data-testid="copy-sign-in"
          onClick={() => {
            onClose();
            account?.signIn();
          }}
        >
          Sign in
        </button>
        <button type="button" data-testid="copy-download" onClick={() => downloadDocument(store)}>
          Download
        </button>
      </div>
    </Dialog>
  );
}
