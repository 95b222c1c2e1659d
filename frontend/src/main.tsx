import { StrictMode } from "react";
import { createRoot } from "react-dom/client";
import { EditorStore } from "./core/store";
import { App } from "./ui/App";
import "./styles.css";

const store = new EditorStore();
// For end-to-end tests and the console: the one store of this page.
(window as unknown as { bondstudio: { store: EditorStore } }).bondstudio = { store };

createRoot(document.getElementById("root")!).render(
  <StrictMode>
    <App store={store} />
  </StrictMode>,
);
