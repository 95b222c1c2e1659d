import { StrictMode } from "react";
import { createRoot } from "react-dom/client";
import { EndTimeChooser } from "./api/endTime";
import { EditorStore } from "./core/store";
import { App } from "./ui/App";
import { SignInGate } from "./ui/SignIn";
import "./styles.css";

const store = new EditorStore();
// For end-to-end tests and the console: the one store of this page.
(window as unknown as { bondstudio: { store: EditorStore } }).bondstudio = { store };
// A new model's end time follows its time constants until the user sets one (api/endTime.ts).
new EndTimeChooser(store).start();

createRoot(document.getElementById("root")!).render(
  <StrictMode>
    {/* With accounts on, the sign-in page until someone is signed in (ui/SignIn.tsx). */}
    <SignInGate>
      <App store={store} />
    </SignInGate>
  </StrictMode>,
);
